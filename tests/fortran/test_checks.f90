! Checks and fields for the Fortran module's tests: a failed check prints
! what failed and vismo's last error, and the program ends with status 1
! from finish_checks.
module test_checks
  use, intrinsic :: iso_fortran_env, only: error_unit, real64
  use vismo, only: vismo_last_error
  implicit none
  private
  public :: check, failures, fill_distance, image_exists

  integer :: failures = 0

contains

  subroutine check(condition, what)
    logical, intent(in) :: condition
    character(len=*), intent(in) :: what
    if (.not. condition) then
      failures = failures + 1
      write (error_unit, '(a)') "CHECK failed: " // what // " (last error: " // vismo_last_error() // ")"
    end if
  end subroutine check

  !> Distance of each node of `values` from `centre`, the node at lbound
  !> sitting at world position `first` (spacing 1).
  subroutine fill_distance(values, first, centre)
    real(real64), intent(out) :: values(:, :, :)
    real(real64), intent(in) :: first(3), centre(3)
    integer :: i, j, k
    do k = 1, size(values, 3)
      do j = 1, size(values, 2)
        do i = 1, size(values, 1)
          values(i, j, k) = norm2(first + real([i - 1, j - 1, k - 1], real64) - centre)
        end do
      end do
    end do
  end subroutine fill_distance

  logical function image_exists(path)
    character(len=*), intent(in) :: path
    integer(kind=8) :: bytes
    inquire (file=path, exist=image_exists, size=bytes)
    image_exists = image_exists .and. bytes > 0
    if (.not. image_exists) write (error_unit, '(a)') "missing image " // path
  end function image_exists

end module test_checks
