! A small Fortran MPI simulation that renders in situ through the module
! vismo: a density advected by a steady, periodic vortex flow on a global
! grid of nodes split into 3-D blocks over any number of ranks. Each rank
! owns disjoint nodes and keeps one ghost layer around them, filled by a
! halo exchange with periodic wrap-around, and tells vismo where its block
! sits in the periodic global grid; the images (an isosurface, a slice and a
! volume, from several views) come from fortran_demo.yaml.
!
! usage: mpirun -np N fortran_demo [CONFIG [STEPS [NODES [DUMP_STEP]]]]
! At DUMP_STEP each rank also writes its fields to
! fortran_demo_fields_RANK.bin (field_dump.f90), for a check of the images.
program fortran_demo
  use, intrinsic :: iso_fortran_env, only: real64
  use mpi
  use vismo
  use halo_exchange, only: block_layout, make_layout, exchange
  use field_dump, only: dumped_field, write_fields
  implicit none
  real(real64), parameter :: pi = acos(-1.0_real64)
  type(block_layout) :: layout
  type(vismo_renderer) :: vis
  real(real64), allocatable, target :: density(:, :, :), vx(:, :, :), vy(:, :, :), vz(:, :, :)
  real(real64), allocatable :: next(:, :, :)
  character(len=256) :: config, argument
  integer :: steps, nodes, step, ierr, rank, images, dump_step
  real(real64) :: h, dt, time

  call mpi_init(ierr)
  call mpi_comm_rank(MPI_COMM_WORLD, rank, ierr)
  config = "fortran_demo.yaml"
  steps = 20
  nodes = 32
  if (command_argument_count() >= 1) call get_command_argument(1, config)
  if (command_argument_count() >= 2) then
    call get_command_argument(2, argument)
    read (argument, *) steps
  end if
  if (command_argument_count() >= 3) then
    call get_command_argument(3, argument)
    read (argument, *) nodes
  end if
  dump_step = -1
  if (command_argument_count() >= 4) then
    call get_command_argument(4, argument)
    read (argument, *) dump_step
  end if

  call make_layout(MPI_COMM_WORLD, nodes, layout)
  h = 1.0_real64 / nodes                     ! the unit cube, periodic
  dt = 0.4_real64 * h                        ! CFL 0.4 for speeds up to 1
  call allocate_fields()
  call set_flow_and_blob()

  call vismo_create(vis, file=trim(config), comm=layout%comm)
  call register_fields()

  time = 0
  do step = 0, steps
    if (step > 0) then
      call advect()
      time = time + dt
    end if
    if (vismo_due(vis, step, time)) then
      call vismo_publish(vis, step, time, images)
      if (rank == 0) print '(a, i0, a, f6.3, a, i0, a)', "step ", step, " time ", time, ": ", images, " images"
    end if
    if (step == dump_step) call dump_fields()
  end do
  call vismo_destroy(vis)
  call mpi_finalize(ierr)

contains

  subroutine allocate_fields()
    integer :: n(3)
    n = layout%owned
    allocate (density(0:n(1) + 1, 0:n(2) + 1, 0:n(3) + 1))
    allocate (next, vx, vy, vz, mold=density)
  end subroutine allocate_fields

  ! A Taylor-Green-like vortex (divergence free, periodic) carrying a
  ! Gaussian blob of density on the owned nodes; the halo exchange fills the
  ! ghosts, so that each holds exactly its neighbour's node.
  subroutine set_flow_and_blob()
    integer :: i, j, k
    real(real64) :: x, y, z
    do k = 1, layout%owned(3)
      do j = 1, layout%owned(2)
        do i = 1, layout%owned(1)
          x = (layout%first(1) + i - 1) * h
          y = (layout%first(2) + j - 1) * h
          z = (layout%first(3) + k - 1) * h
          vx(i, j, k) = sin(2 * pi * x) * cos(2 * pi * y)
          vy(i, j, k) = -cos(2 * pi * x) * sin(2 * pi * y)
          vz(i, j, k) = 0.3_real64 * sin(2 * pi * z)
          density(i, j, k) = 1 + 2 * exp(-((x - 0.5_real64)**2 + (y - 0.3_real64)**2 + (z - 0.5_real64)**2) / 0.02_real64)
        end do
      end do
    end do
    call exchange(layout, density)
    call exchange(layout, vx)
    call exchange(layout, vy)
    call exchange(layout, vz)
  end subroutine set_flow_and_blob

  ! Each rank's owned nodes, its ghost layer and its place in the periodic
  ! global grid: vismo renders the cells between blocks and across the
  ! periodic wrap from the ghost layer above the owned nodes, and computes
  ! normals at block faces from the ghosts on both sides.
  subroutine register_fields()
    call register("density", density)
    call register("vx", vx)
    call register("vy", vy)
    call register("vz", vz)
  end subroutine register_fields

  subroutine register(name, values)
    character(len=*), intent(in) :: name
    real(real64), intent(in), target :: values(:, :, :)
    call vismo_add_field(vis, name, values, owned=layout%owned, origin=(layout%first - 1) * h, spacing=[h, h, h], &
                         ghosts=1, global_offset=layout%first - 1, global_dims=[nodes, nodes, nodes], &
                         periodic=[.true., .true., .true.], ownership=VISMO_OWNERSHIP_DISJOINT)
  end subroutine register

  ! This rank's fields, as registered, for a renderer without MPI to draw again.
  subroutine dump_fields()
    character(len=64) :: path
    write (path, '(a, i4.4, a)') "fortran_demo_fields_", rank, ".bin"
    call write_fields(trim(path), step, time, [nodes, nodes, nodes], layout%first - 1, layout%owned, [1, 1, 1], &
                      [1, 1, 1], [.true., .true., .true.], (layout%first - 1) * h, [h, h, h], &
                      [dumped_field("density", density), dumped_field("vx", vx), dumped_field("vy", vy), &
                       dumped_field("vz", vz)])
  end subroutine dump_fields

  ! One first-order upwind step of d(density)/dt + v . grad(density) = 0
  ! over the owned nodes, then the halo exchange refills the ghosts.
  subroutine advect()
    integer :: i, j, k
    real(real64) :: gx, gy, gz
    do k = 1, layout%owned(3)
      do j = 1, layout%owned(2)
        do i = 1, layout%owned(1)
          gx = merge(density(i, j, k) - density(i - 1, j, k), density(i + 1, j, k) - density(i, j, k), vx(i, j, k) > 0)
          gy = merge(density(i, j, k) - density(i, j - 1, k), density(i, j + 1, k) - density(i, j, k), vy(i, j, k) > 0)
          gz = merge(density(i, j, k) - density(i, j, k - 1), density(i, j, k + 1) - density(i, j, k), vz(i, j, k) > 0)
          next(i, j, k) = density(i, j, k) - dt / h * (vx(i, j, k) * gx + vy(i, j, k) * gy + vz(i, j, k) * gz)
        end do
      end do
    end do
    density(1:layout%owned(1), 1:layout%owned(2), 1:layout%owned(3)) = &
      next(1:layout%owned(1), 1:layout%owned(2), 1:layout%owned(3))
    call exchange(layout, density)
  end subroutine advect

end program fortran_demo
