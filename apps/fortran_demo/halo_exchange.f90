! The fortran demo's domain decomposition: a periodic Cartesian
! communicator over the ranks, each rank's owned nodes of the global grid,
! and the exchange that fills one ghost layer from the neighbours.
module halo_exchange
  use, intrinsic :: iso_fortran_env, only: real64
  use mpi
  implicit none
  private
  public :: block_layout, make_layout, exchange

  type :: block_layout
    integer :: comm = MPI_COMM_NULL
    integer :: dims(3) = 1, coords(3) = 0
    !> Nodes this rank owns along each axis, and the global index (1-based)
    !> of the first of them.
    integer :: owned(3) = 0, first(3) = 1
    !> Ranks below and above along each axis (periodic).
    integer :: below(3) = MPI_PROC_NULL, above(3) = MPI_PROC_NULL
  end type block_layout

contains

  !> Splits `nodes`^3 global nodes over the ranks of `comm` in 3-D blocks.
  subroutine make_layout(comm, nodes, layout)
    integer, intent(in) :: comm, nodes
    type(block_layout), intent(out) :: layout
    integer :: ranks, rank, axis, ierr, base, extra
    call mpi_comm_size(comm, ranks, ierr)
    layout%dims = 0
    call mpi_dims_create(ranks, 3, layout%dims, ierr)
    call mpi_cart_create(comm, 3, layout%dims, [.true., .true., .true.], .true., layout%comm, ierr)
    call mpi_comm_rank(layout%comm, rank, ierr)
    call mpi_cart_coords(layout%comm, rank, 3, layout%coords, ierr)
    do axis = 1, 3
      base = nodes / layout%dims(axis)
      extra = mod(nodes, layout%dims(axis))
      layout%owned(axis) = base + merge(1, 0, layout%coords(axis) < extra)
      layout%first(axis) = layout%coords(axis) * base + min(layout%coords(axis), extra) + 1
      call mpi_cart_shift(layout%comm, axis - 1, 1, layout%below(axis), layout%above(axis), ierr)
    end do
  end subroutine make_layout

  !> Fills the ghost layer of `a` (owned nodes 1..owned, ghosts 0 and
  !> owned + 1) from the neighbours, axis by axis; each plane sent spans the
  !> ghosts of the axes before it, so edges and corners are filled too.
  subroutine exchange(layout, a)
    type(block_layout), intent(in) :: layout
    real(real64), intent(inout) :: a(0:, 0:, 0:)
    real(real64), allocatable :: send(:, :), receive(:, :)
    integer :: n(3), ierr
    n = layout%owned
    ! x: planes a(i, :, :)
    allocate (send(0:n(2) + 1, 0:n(3) + 1), receive(0:n(2) + 1, 0:n(3) + 1))
    send = a(n(1), :, :)
    call shift(send, receive, layout%above(1), layout%below(1))
    a(0, :, :) = receive
    send = a(1, :, :)
    call shift(send, receive, layout%below(1), layout%above(1))
    a(n(1) + 1, :, :) = receive
    deallocate (send, receive)
    ! y: planes a(:, j, :)
    allocate (send(0:n(1) + 1, 0:n(3) + 1), receive(0:n(1) + 1, 0:n(3) + 1))
    send = a(:, n(2), :)
    call shift(send, receive, layout%above(2), layout%below(2))
    a(:, 0, :) = receive
    send = a(:, 1, :)
    call shift(send, receive, layout%below(2), layout%above(2))
    a(:, n(2) + 1, :) = receive
    deallocate (send, receive)
    ! z: planes a(:, :, k)
    allocate (send(0:n(1) + 1, 0:n(2) + 1), receive(0:n(1) + 1, 0:n(2) + 1))
    send = a(:, :, n(3))
    call shift(send, receive, layout%above(3), layout%below(3))
    a(:, :, 0) = receive
    send = a(:, :, 1)
    call shift(send, receive, layout%below(3), layout%above(3))
    a(:, :, n(3) + 1) = receive

  contains

    subroutine shift(outgoing, incoming, destination, source)
      real(real64), intent(in) :: outgoing(:, :)
      real(real64), intent(out) :: incoming(:, :)
      integer, intent(in) :: destination, source
      call mpi_sendrecv(outgoing, size(outgoing), MPI_DOUBLE_PRECISION, destination, 0, incoming, size(incoming), &
                        MPI_DOUBLE_PRECISION, source, 0, layout%comm, MPI_STATUS_IGNORE, ierr)
    end subroutine shift

  end subroutine exchange

end module halo_exchange
