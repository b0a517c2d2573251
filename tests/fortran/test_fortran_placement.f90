! Placements through the Fortran module at 1 and 2 ranks: a field periodic
! along x, split along x, each rank owning disjoint nodes with one ghost
! layer and registering global_offset=, global_dims=, periodic= and
! ownership=, real64 and real32, draws bitwise the slices the same values
! draw when every rank registers its nodes up to the first node of the next
! rank (the last rank up to the copy of node 0) without a placement.
program test_fortran_placement
  use, intrinsic :: iso_fortran_env, only: int64, real32, real64
  use mpi
  use vismo
  use test_checks
  implicit none
  integer, parameter :: n = 12, ny = 9, nz = 8   ! global nodes; x is periodic
  real(real64), parameter :: pi = acos(-1.0_real64)
  character(len=*), parameter :: nl = new_line("a")
  type(vismo_renderer) :: r
  real(real64), allocatable :: reference64(:, :, :), placed64(:, :, :)
  real(real32), allocatable :: reference32(:, :, :), placed32(:, :, :)
  character(len=:), allocatable :: output, config
  character(len=16) :: ranks_text
  integer :: ierr, rank, ranks, first, owned, images, all_failures
  integer :: i, j, k

  call mpi_init(ierr)
  call mpi_comm_rank(MPI_COMM_WORLD, rank, ierr)
  call mpi_comm_size(MPI_COMM_WORLD, ranks, ierr)
  write (ranks_text, '(i0)') ranks
  output = VISMO_TEST_OUTPUT // "/placement_np" // trim(ranks_text)
  config = "image: {width: 40, height: 32}" // nl // &
           "output: {directory: " // output // ", name: ""{scene}_{view}"", asynchronous: false}" // nl // &
           "scenes:" // nl // &
           scene("reference64") // scene("placed64") // scene("reference32") // scene("placed32")

  ! Rank r owns global nodes first .. first + owned - 1 along x.
  first = rank * (n / ranks)
  owned = merge(n - first, n / ranks, rank == ranks - 1)
  allocate (reference64(owned + 1, ny, nz), placed64(0:owned + 1, ny, nz))
  do k = 1, nz
    do j = 1, ny
      do i = 0, owned + 1
        placed64(i, j, k) = value_at(first + i - 1, j - 1, k - 1)
      end do
    end do
  end do
  reference64 = placed64(1:owned + 1, :, :)
  reference32 = real(reference64, real32)
  placed32 = real(placed64, real32)

  call vismo_create(r, text=config, comm=MPI_COMM_WORLD, ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_create")
  call vismo_add_field(r, "reference64", reference64, owned=[owned + 1, ny, nz], origin=[real(first, real64), 0d0, 0d0], &
                       spacing=[1d0, 1d0, 1d0], ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_add_field reference64")
  call vismo_add_field(r, "reference32", reference32, owned=[owned + 1, ny, nz], origin=[real(first, real64), 0d0, 0d0], &
                       spacing=[1d0, 1d0, 1d0], ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_add_field reference32")
  call vismo_add_field(r, "placed64", placed64, owned=[owned, ny, nz], origin=[real(first, real64), 0d0, 0d0], &
                       spacing=[1d0, 1d0, 1d0], ghost_low=[1, 0, 0], ghost_high=[1, 0, 0], &
                       global_offset=[first, 0, 0], global_dims=[n, ny, nz], periodic=[.true., .false., .false.], &
                       ownership=VISMO_OWNERSHIP_DISJOINT, ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_add_field placed64")
  call vismo_add_field(r, "placed32", placed32, owned=[owned, ny, nz], origin=[real(first, real64), 0d0, 0d0], &
                       spacing=[1d0, 1d0, 1d0], ghost_low=[1, 0, 0], ghost_high=[1, 0, 0], &
                       global_offset=[first, 0, 0], global_dims=[n, ny, nz], periodic=[.true., .false., .false.], &
                       ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_add_field placed32 (ownership defaults to disjoint)")
  call vismo_publish(r, 0, 0d0, images, ierr)
  call check(ierr == VISMO_OK .and. images == 8, "vismo_publish made 8 images")
  call vismo_destroy(r, ierr)
  call check(ierr == VISMO_OK, "vismo_destroy")

  ! Any rank may have written an image (images are spread over the ranks).
  call mpi_barrier(MPI_COMM_WORLD, ierr)
  if (rank == 0) then
    call check(same_bytes(output // "/reference64_top.png", output // "/placed64_top.png"), "placed64 top")
    call check(same_bytes(output // "/reference64_oblique.png", output // "/placed64_oblique.png"), &
               "placed64 oblique")
    call check(same_bytes(output // "/reference32_top.png", output // "/placed32_top.png"), "placed32 top")
    call check(same_bytes(output // "/reference32_oblique.png", output // "/placed32_oblique.png"), &
               "placed32 oblique")
  end if
  call mpi_allreduce(failures, all_failures, 1, MPI_INTEGER, MPI_SUM, MPI_COMM_WORLD, ierr)
  deallocate (reference64, placed64, reference32, placed32)
  call mpi_finalize(ierr)
  if (all_failures > 0) error stop 1
  if (rank == 0) print '(a, i0, a)', "fortran placement at ", ranks, " ranks: ok"

contains

  ! Periodic along x: node x beyond the grid takes the value of the node it
  ! copies, bit for bit, as a halo exchange fills it.
  real(real64) function value_at(x, y, z)
    integer, intent(in) :: x, y, z
    value_at = cos(2 * pi * modulo(x, n) / n) * (0.5_real64 + 0.05_real64 * y) + 0.02_real64 * z
  end function value_at

  ! Two slices of `field` across the wrap cell and the rank faces, from above and obliquely.
  function scene(field) result(text)
    character(len=*), intent(in) :: field
    character(len=:), allocatable :: text
    text = "  - name: " // field // nl // &
           "    slices: [{field: " // field // ", point: [6, 4, 3.5], normal: [0, 0, 1], range: [-1, 1]}," // nl // &
           "             {field: " // field // ", point: [6, 4, 3.5], normal: [0, 1, 0], range: [-1, 1], " // &
           "opacity: 0.5}]" // nl // &
           "    views:" // nl // &
           "      - {name: top, eye: [6, 4, 40], target: [6, 4, 3.5], up: [0, 1, 0]}" // nl // &
           "      - {name: oblique, eye: [26, -16, 24], target: [6, 4, 3.5], up: [0, 0, 1]}" // nl
  end function scene

  ! Whether the files at `a` and `b` exist, are not empty and hold the same bytes.
  logical function same_bytes(a, b)
    character(len=*), intent(in) :: a, b
    character(len=:), allocatable :: bytes_a, bytes_b
    same_bytes = image_exists(a)
    if (.not. same_bytes) return
    same_bytes = image_exists(b)
    if (.not. same_bytes) return
    call read_bytes(a, bytes_a)
    call read_bytes(b, bytes_b)
    same_bytes = bytes_a == bytes_b .and. len(bytes_a) == len(bytes_b)
  end function same_bytes

  subroutine read_bytes(path, bytes)
    character(len=*), intent(in) :: path
    character(len=:), allocatable, intent(out) :: bytes
    integer(int64) :: size_in_bytes
    integer :: unit
    inquire (file=path, size=size_in_bytes)
    allocate (character(len=size_in_bytes) :: bytes)
    open (newunit=unit, file=path, access="stream", form="unformatted", action="read")
    read (unit) bytes
    close (unit)
  end subroutine read_bytes

end program test_fortran_placement
