! Without ierr a failed call prints its message on stderr and stops the
! program, on every rank: a collective vismo_create with a bad configuration
! over MPI_COMM_WORLD, or (argument "shape") a local vismo_add_field whose
! array does not match its declared shape.
program test_fortran_stop
  use, intrinsic :: iso_fortran_env, only: real64
  use mpi
  use vismo
  implicit none
  type(vismo_renderer) :: r
  real(real64) :: rho(6, 6, 6)
  character(len=16) :: mode
  integer :: ierr
  call mpi_init(ierr)
  call get_command_argument(1, mode)
  rho = 1
  if (mode == "shape") then
    call vismo_create(r, text="scenes: [{name: s, isosurfaces: [{level: 1}], views: [{name: v}]}]", &
                      comm=MPI_COMM_WORLD)
    call vismo_add_field(r, "rho", rho, owned=[6, 6, 5], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0])
  else
    call vismo_create(r, text="scenes: 3", comm=MPI_COMM_WORLD)
  end if
  print '(a)', "not stopped"
  call mpi_finalize(ierr)
end program test_fortran_stop
