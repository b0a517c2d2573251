! Writes one rank's block of the demo's fields to a raw binary file, so that
! a program without MPI can render the same fields again (the fortran_demo
! tests compare its images with the demo's). Stream access, this machine's
! byte order, in order:
!   character(8)  "VISMODMP"         integer(int32) version (1)
!   integer(int64) step              real(real64)   time
!   integer(int32) global_dims(3), global_offset(3), owned(3), ghost_low(3), ghost_high(3), periodic(3) (0/1)
!   real(real64)   origin(3), spacing(3)
!   integer(int32) field count, then per field: character(16) name (blank padded) and
!                  its whole array (owned + ghosts), real64, x fastest
module field_dump
  use, intrinsic :: iso_fortran_env, only: int32, int64, real64
  implicit none
  private
  public :: dumped_field, write_fields

  !> A field to write: its name and its whole array, ghosts included.
  type :: dumped_field
    character(len=16) :: name = ""
    real(real64), pointer, contiguous :: values(:, :, :) => null()
  end type dumped_field

contains

  !> Writes `fields` to `path`; the placement arguments are those the
  !> fields were registered with.
  subroutine write_fields(path, step, time, global_dims, global_offset, owned, ghost_low, ghost_high, periodic, &
                          origin, spacing, fields)
    character(len=*), intent(in) :: path
    integer, intent(in) :: step
    real(real64), intent(in) :: time
    integer, intent(in) :: global_dims(3), global_offset(3), owned(3), ghost_low(3), ghost_high(3)
    logical, intent(in) :: periodic(3)
    real(real64), intent(in) :: origin(3), spacing(3)
    type(dumped_field), intent(in) :: fields(:)
    integer :: unit, f
    open (newunit=unit, file=path, access="stream", form="unformatted", status="replace", action="write")
    write (unit) "VISMODMP", 1_int32, int(step, int64), time
    write (unit) int(global_dims, int32), int(global_offset, int32), int(owned, int32), int(ghost_low, int32), &
      int(ghost_high, int32), merge(1_int32, 0_int32, periodic)
    write (unit) origin, spacing, int(size(fields), int32)
    do f = 1, size(fields)
      write (unit) fields(f)%name, fields(f)%values
    end do
    close (unit)
  end subroutine write_fields

end module field_dump
