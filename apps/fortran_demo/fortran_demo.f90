! A small Fortran MPI simulation that renders in situ through the module
! vismo: a density advected by a steady, periodic vortex flow on a global
! grid of nodes split into 3-D blocks over any number of ranks. Each rank
! owns disjoint nodes and keeps one ghost layer around them, filled by a
! halo exchange with periodic wrap-around; the images (an isosurface, a
! slice and a volume, from several views) come from fortran_demo.yaml.
!
! usage: mpirun -np N fortran_demo [CONFIG [STEPS [NODES]]]
program fortran_demo
  use, intrinsic :: iso_fortran_env, only: real64
  use mpi
  use vismo
  use halo_exchange, only: block_layout, make_layout, exchange
  implicit none
  real(real64), parameter :: pi = acos(-1.0_real64)
  type(block_layout) :: layout
  type(vismo_renderer) :: vis
  real(real64), allocatable :: density(:, :, :), next(:, :, :), vx(:, :, :), vy(:, :, :), vz(:, :, :)
  character(len=256) :: config, argument
  integer :: steps, nodes, step, ierr, rank, images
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

  call make_layout(MPI_COMM_WORLD, nodes, layout)
  h = 1.0_real64 / nodes                     ! the unit cube, periodic
  dt = 0.4_real64 * h                        ! CFL 0.4 for speeds up to 1
  call allocate_fields()
  call set_flow_and_blob()

  call vismo_create(vis, file=trim(config), comm=layout%comm)
  ! vismo sees the owned nodes and the ghost layer above them: neighbouring
  ! blocks then share a face, and the last one reaches the periodic wrap.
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
  ! Gaussian blob of density; ghosts filled analytically at the start.
  subroutine set_flow_and_blob()
    integer :: i, j, k
    real(real64) :: x, y, z
    do k = lbound(density, 3), ubound(density, 3)
      do j = lbound(density, 2), ubound(density, 2)
        do i = lbound(density, 1), ubound(density, 1)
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
  end subroutine set_flow_and_blob

  subroutine register_fields()
    real(real64) :: origin(3)
    integer :: rendered(3)
    origin = (layout%first - 1) * h
    rendered = layout%owned + 1
    call vismo_add_field(vis, "density", density, owned=rendered, origin=origin, spacing=[h, h, h], &
                         ghost_low=[1, 1, 1], ghost_high=[0, 0, 0])
    call vismo_add_field(vis, "vx", vx, owned=rendered, origin=origin, spacing=[h, h, h], &
                         ghost_low=[1, 1, 1], ghost_high=[0, 0, 0])
    call vismo_add_field(vis, "vy", vy, owned=rendered, origin=origin, spacing=[h, h, h], &
                         ghost_low=[1, 1, 1], ghost_high=[0, 0, 0])
    call vismo_add_field(vis, "vz", vz, owned=rendered, origin=origin, spacing=[h, h, h], &
                         ghost_low=[1, 1, 1], ghost_high=[0, 0, 0])
  end subroutine register_fields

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
