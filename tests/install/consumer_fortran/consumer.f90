! Renders a sphere of 12^3 nodes with one ghost layer through the installed
! Fortran module vismo, and checks the image and a shape error.
program vismo_fortran_consumer
  use, intrinsic :: iso_fortran_env, only: real64
  use vismo
  implicit none
  real(real64) :: rho(0:13, 0:13, 0:13)
  type(vismo_renderer) :: r
  integer :: i, j, k, ierr, images
  logical :: image_ok, shape_error_ok
  do k = 0, 13
    do j = 0, 13
      do i = 0, 13
        rho(i, j, k) = norm2(real([i, j, k], real64) - 6.5d0)
      end do
    end do
  end do
  call vismo_create(r, text="image: {width: 16, height: 16}" // new_line("a") // &
                    "output: {name: fortran_consumer}" // new_line("a") // &
                    "scenes: [{name: s, isosurfaces: [{field: rho, level: 4}], views: [{name: v}]}]")
  call vismo_add_field(r, "rho", rho, owned=[12, 12, 13], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghosts=1, ierr=ierr)
  shape_error_ok = ierr == VISMO_ERROR_INVALID_ARGUMENT
  call vismo_add_field(r, "rho", rho, owned=[12, 12, 12], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], ghosts=1)
  call vismo_publish(r, 0, 0d0, images)
  call vismo_destroy(r)
  inquire (file="fortran_consumer.png", exist=image_ok)
  print '(a, a, a, l1, a, l1, a, i0)', "vismo ", vismo_version(), ": image ", image_ok, ", shape error ", &
    shape_error_ok, ", images ", images
  if (.not. (image_ok .and. shape_error_ok .and. images == 1)) error stop 1
  print '(a)', "vismo fortran consumer: ok"
end program vismo_fortran_consumer
