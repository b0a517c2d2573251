! The Fortran module with use mpi_f08: the communicator passes as
! comm%MPI_VAL, on a communicator split from MPI_COMM_WORLD.
program test_fortran_f08
  use, intrinsic :: iso_fortran_env, only: real64
  use mpi_f08
  use vismo
  use test_checks
  implicit none
  type(MPI_Comm) :: comm
  type(vismo_renderer) :: r
  real(real64) :: rho(8, 8, 8)
  integer :: ierr, rank, images, any_failed
  call mpi_init(ierr)
  call mpi_comm_split(MPI_COMM_WORLD, 0, 0, comm, ierr)
  call mpi_comm_rank(comm, rank, ierr)
  call fill_distance(rho, [real(7 * rank, real64), 0d0, 0d0], [3.5d0, 3.5d0, 3.5d0])
  call vismo_create(r, comm=comm%MPI_VAL, ierr=ierr, text= &
    "image: {width: 16, height: 16}" // new_line("a") // &
    "output: {directory: " // VISMO_TEST_OUTPUT // "/f08, asynchronous: false}" // new_line("a") // &
    "scenes: [{name: s, isosurfaces: [{field: rho, level: 3}], views: [{name: v}]}]")
  call check(ierr == VISMO_OK, "vismo_create with comm%MPI_VAL")
  call vismo_add_field(r, "rho", rho, [8, 8, 8], [real(7 * rank, real64), 0d0, 0d0], [1d0, 1d0, 1d0], ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_add_field")
  call vismo_publish(r, 1, 0.1d0, images, ierr)
  call check(ierr == VISMO_OK .and. images == 1, "vismo_publish")
  call vismo_destroy(r, ierr)
  call check(ierr == VISMO_OK, "vismo_destroy")
  call check(image_exists(VISMO_TEST_OUTPUT // "/f08/s_v_000001.png"), "the image")
  call mpi_allreduce(failures, any_failed, 1, MPI_INTEGER, MPI_MAX, comm, ierr)
  call mpi_comm_free(comm, ierr)
  if (rank == 0 .and. any_failed == 0) print '(a)', "fortran with mpi_f08: ok"
  call mpi_finalize(ierr)
  if (any_failed > 0) error stop 1
end program test_fortran_f08
