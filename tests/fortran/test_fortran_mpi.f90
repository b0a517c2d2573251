! The Fortran module over MPI (use mpi): ranks split the x axis, each owning
! its nodes with one ghost layer around them, and render isosurfaces (a
! level and mean + sigma), slices and volumes of real64 and real32 fields
! and of a constant field, from axis-aligned and orbit views. Built with
! -ffpe-trap=invalid,zero,overflow as the codes it serves are.
program test_fortran_mpi
  use, intrinsic :: iso_fortran_env, only: real32, real64
  use mpi
  use vismo
  use test_checks
  implicit none
  integer, parameter :: n = 8
  character(len=*), parameter :: nl = new_line("a")
  character(len=*), parameter :: views = &
    "    views:" // nl // &
    "      - {name: along_x, eye: [40, 4, 4], target: [4, 4, 4], up: [0, 0, 1]}" // nl // &
    "      - {name: along_z, eye: [4, 4, 40], target: [4, 4, 4], up: [0, 1, 0]}" // nl // &
    "      - {name: orbit, elevation: 30}" // nl
  character(len=*), parameter :: config = &
    "image: {width: 24, height: 16}" // nl // &
    "output: {directory: " // VISMO_TEST_OUTPUT // "/mpi, name: '{scene}_{view}_{step}'}" // nl // &
    "scenes:" // nl // &
    "  - name: surface" // nl // &
    "    trigger: {every_steps: 2}" // nl // &
    "    isosurfaces: [{field: rho, level: 3}, {field: rho, sigmas: 1, opacity: 0.5}]" // nl // views // &
    "  - name: cut" // nl // &
    "    trigger: {every_steps: 2}" // nl // &
    "    slices: [{field: rho, point: [4, 4, 4], normal: [1, 0, 0]}]" // nl // views // &
    "  - name: fog" // nl // &
    "    trigger: {every_steps: 2}" // nl // &
    "    volume: {field: heat, range: [0, 8], gaussian: {centre: 4, width: 1, peak: 2}}" // nl // views // &
    "  - name: flat" // nl // &
    "    trigger: {every_steps: 2}" // nl // &
    "    isosurfaces: [{field: flat, level: 1}, {field: flat, sigmas: 1}]" // nl // &
    "    slices: [{field: flat, point: [4, 4, 4], normal: [0, 1, 0]}]" // nl // &
    "    volume: {field: flat, range: [0, 2], extinction: [[0, 0], [2, 1]]}" // nl // views
  character(len=*), parameter :: scene_names(4) = [character(len=7) :: "surface", "cut", "fog", "flat"]
  character(len=*), parameter :: view_names(3) = [character(len=7) :: "along_x", "along_z", "orbit"]
  type(vismo_renderer) :: r
  real(real64), allocatable :: rho(:, :, :), flat(:, :, :)
  real(real32), allocatable :: heat(:, :, :)
  real(real64) :: origin(3), centre(3)
  integer :: ierr, rank, ranks, step, images, total, s, v, any_failed
  character(len=256) :: path

  call mpi_init(ierr)
  call mpi_comm_rank(MPI_COMM_WORLD, rank, ierr)
  call mpi_comm_size(MPI_COMM_WORLD, ranks, ierr)

  ! Rank k owns x nodes 7k .. 7k + 7 (n nodes; neighbours share a face),
  ! plus one ghost layer on every side.
  origin = [real(rank * (n - 1), real64), 0d0, 0d0]
  centre = [0.5d0 * ranks * (n - 1), 3.5d0, 3.5d0]
  allocate (rho(0:n + 1, 0:n + 1, 0:n + 1), flat(0:n + 1, 0:n + 1, 0:n + 1), heat(n, n, n))
  call fill_distance(rho, origin - 1, centre)
  heat = real(8 - rho(1:n, 1:n, 1:n), real32)
  flat = 1

  call vismo_create(r, text=config, comm=MPI_COMM_WORLD, ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_create over MPI_COMM_WORLD")
  call vismo_add_field(r, "rho", rho, owned=[n, n, n], origin=origin, spacing=[1d0, 1d0, 1d0], ghosts=1, ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_add_field rho (real64, ghosts)")
  call vismo_add_field(r, "heat", heat, owned=[n, n, n], origin=origin, spacing=[1d0, 1d0, 1d0], ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_add_field heat (real32)")
  call vismo_add_field(r, "flat", flat, owned=[n, n, n], origin=origin, spacing=[1d0, 1d0, 1d0], ghosts=1, ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_add_field flat (constant)")

  total = 0
  do step = 0, 3
    if (.not. vismo_due(r, step, 0.1d0 * step, ierr)) cycle
    call vismo_publish(r, step, 0.1d0 * step, images, ierr)
    call check(ierr == VISMO_OK, "vismo_publish")
    total = total + images
  end do
  call vismo_close(r, ierr)
  call check(ierr == VISMO_OK, "vismo_close")
  call check(total == 2 * 4 * 3, "12 images at each of steps 0 and 2")
  call vismo_destroy(r, ierr)
  call check(ierr == VISMO_OK, "vismo_destroy")

  call mpi_barrier(MPI_COMM_WORLD, ierr)
  do s = 1, size(scene_names)
    do v = 1, size(view_names)
      write (path, '(a, "/mpi/", a, "_", a, "_2.png")') VISMO_TEST_OUTPUT, trim(scene_names(s)), trim(view_names(v))
      call check(image_exists(trim(path)), "image " // trim(path))
    end do
  end do

  call mpi_allreduce(failures, any_failed, 1, MPI_INTEGER, MPI_MAX, MPI_COMM_WORLD, ierr)
  if (rank == 0 .and. any_failed == 0) print '(a, i0, a)', "fortran over ", ranks, " ranks: ok"
  call mpi_finalize(ierr)
  if (any_failed > 0) error stop 1
end program test_fortran_mpi
