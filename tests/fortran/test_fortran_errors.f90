! Errors of the Fortran module with ierr: shapes checked against the declared
! owned nodes and ghosts, sections, placements in the global grid,
! configurations, and every status named.
program test_fortran_errors
  use, intrinsic :: iso_fortran_env, only: int64, real32, real64
  use vismo
  use test_checks
  implicit none
  character(len=*), parameter :: config = &
    "image: {width: 8, height: 8}" // new_line("a") // &
    "output: {directory: " // VISMO_TEST_OUTPUT // "/errors}" // new_line("a") // &
    "scenes:" // new_line("a") // &
    "  - name: s" // new_line("a") // &
    "    isosurfaces: [{field: rho, level: 3}]" // new_line("a") // &
    "    views: [{name: v}]" // new_line("a")
  type(vismo_renderer) :: r
  real(real64), allocatable :: rho(:, :, :)
  real(real32), allocatable :: thin(:, :, :), rho32(:, :, :)
  integer :: ierr, images
  logical :: due

  call check(index(vismo_version(), ".") > 0, "vismo_version has MAJOR.MINOR.PATCH")

  call vismo_create(r, text=config, file="x.yaml", ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "file= and text= together are refused")
  call vismo_create(r, text="scenes:" // new_line("a") // "  - name: s" // new_line("a") // "    isosurface: []", &
                    ierr=ierr)
  call check(ierr == VISMO_ERROR_CONFIG, "a bad configuration gives VISMO_ERROR_CONFIG")
  call check(index(vismo_last_error(), "3:5: scenes[0].isosurface") > 0, "the message has line, column and key")
  call vismo_create(r, file="/nonexistent/vismo.yaml", ierr=ierr)
  call check(ierr /= VISMO_OK, "a missing file is refused")
  call check(index(vismo_last_error(), "/nonexistent/vismo.yaml") > 0, "the message names the missing file")

  call vismo_create(r, text=config, ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_create")

  ! 10 x 10 x 8 owned nodes and one ghost layer, indexed as simulations do.
  allocate (rho(0:11, 0:11, 0:9))
  call fill_distance(rho, [-1.0_real64, -1.0_real64, -1.0_real64], [4.5_real64, 4.5_real64, 3.5_real64])
  call vismo_add_field(r, "rho", rho, owned=[10, 10, 9], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghosts=1, ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "a shape that does not match is refused")
  call check(index(vismo_last_error(), "field 'rho' has shape 12x12x10, but owned nodes 10x10x9 with ghosts " // &
                   "1/1/1 below and 1/1/1 above make 12x12x11") > 0, "the shape message names field and sizes")
  call vismo_add_field(r, "rho", rho(::2, :, :), owned=[4, 10, 8], origin=[0d0, 0d0, 0d0], &
                       spacing=[1d0, 1d0, 1d0], ghosts=1, ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "a strided section is refused")
  call check(index(vismo_last_error(), "not contiguous") > 0, "the message says the section is not contiguous")
  call vismo_add_field(r, "rho", rho, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghosts=1, ghost_low=[1, 1, 1], ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "ghosts= and ghost_low= together are refused")
  call vismo_add_field(r, "rho", rho, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, -1d0, 1d0], &
                       ghosts=1, ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "negative spacing is refused by the library")
  call check(index(vismo_last_error(), "field 'rho'") > 0, "the message of the library names the field")

  ! Placements: the 10 x 10 x 8 owned nodes at global node (0, 0, 0) of 20 x 10 x 8.
  call vismo_add_field(r, "rho", rho, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghosts=1, global_offset=[0, 0, 0], ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "global_offset= without global_dims= is refused")
  call check(index(vismo_last_error(), "field 'rho': a placement needs both global_offset= and global_dims=") > 0, &
             "the message names the field and both arguments")
  call vismo_add_field(r, "rho", rho, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghosts=1, periodic=[.true., .false., .false.], ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "periodic= without a placement is refused")
  call vismo_add_field(r, "rho", rho, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghosts=1, global_offset=[11, 0, 0], global_dims=[20, 10, 8], ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "owned nodes past the global grid are refused")
  call check(index(vismo_last_error(), "field 'rho' lies outside the global grid along x: owned nodes 11..20 of 20") &
             > 0, "the message names the field and the global nodes")
  call vismo_add_field(r, "rho", rho, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghosts=1, global_offset=[0, 0, 0], global_dims=[20, 10, 8], ownership=7, ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "an unknown ownership is refused")
  call check(index(vismo_last_error(), "field 'rho' has placement ownership 7") > 0, "the message names it")
  call vismo_add_field(r, "rho", rho, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghost_low=[2, 1, 1], ghost_high=[0, 1, 1], global_offset=[0, 0, 0], global_dims=[20, 10, 8], &
                       ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "a disjoint block without the ghost its neighbour's cell needs")
  call check(index(vismo_last_error(), "field 'rho' needs a high ghost layer along x: the cell from its last " // &
                   "owned node (global 9) to the next block's first node") > 0, "the message names axis and node")
  call vismo_add_field(r, "rho", rho, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghost_low=[2, 1, 1], ghost_high=[0, 1, 1], global_offset=[10, 0, 0], &
                       global_dims=[20, 10, 8], periodic=[.true., .false., .false.], ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "the last block of a periodic axis without a ghost above")
  call check(index(vismo_last_error(), "periodic wrap") > 0, "the message names the periodic wrap")
  call vismo_add_field(r, "rho", rho, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghost_low=[2, 1, 1], ghost_high=[0, 1, 1], global_offset=[10, 0, 0], &
                       global_dims=[20, 10, 8], periodic=[.true., .false., .false.], &
                       ownership=VISMO_OWNERSHIP_SHARED_FACES, ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "shared faces: the periodic wrap needs the ghost too")
  call vismo_add_field(r, "rho", rho, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghosts=1, global_offset=[0, 0, 0], global_dims=[20, 10, 8], ierr=ierr)
  call check(ierr == VISMO_OK, "a disjoint block with its ghost layer (ownership defaults to disjoint)")
  allocate (rho32(0:11, 0:11, 0:9))
  rho32 = real(rho, real32)
  call vismo_add_field(r, "rho32", rho32, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghosts=1, global_offset=[0, 3, 0], global_dims=[20, 10, 8], ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "a real32 field past the global grid is refused")
  call check(index(vismo_last_error(), "field 'rho32' lies outside the global grid along y") > 0, &
             "the real32 message names the field")

  allocate (thin(10, 10, 1))
  thin = 1
  call vismo_add_field(r, "thin", thin, owned=[10, 10, 1], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ierr=ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "a block one node thick is refused")
  call check(index(vismo_last_error(), "1 owned nodes along z") > 0, "the message counts the owned nodes")

  call vismo_add_field(r, "rho", rho, owned=[10, 10, 8], origin=[0d0, 0d0, 0d0], spacing=[1d0, 1d0, 1d0], &
                       ghost_low=[1, 1, 1], ghost_high=[1, 1, 1], ierr=ierr)
  call check(ierr == VISMO_OK, "vismo_add_field with ghost_low= and ghost_high=")
  due = vismo_due(r, 3, 0.5d0, ierr)
  call check(ierr == VISMO_OK .and. due, "vismo_due with a default integer step")
  due = vismo_due(r, 4_int64, 0.5d0, ierr)
  call check(ierr == VISMO_OK .and. due, "vismo_due with an int64 step")
  call vismo_publish(r, 4, 0.5d0, images, ierr)
  call check(ierr == VISMO_OK .and. images == 1, "vismo_publish made one image")
  call vismo_close(r, ierr)
  call check(ierr == VISMO_OK, "vismo_close")
  call check(image_exists(VISMO_TEST_OUTPUT // "/errors/s_v_000004.png"), "the image is on disk")
  call vismo_destroy(r, ierr)
  call check(ierr == VISMO_OK, "vismo_destroy")
  call vismo_publish(r, 5, 0.6d0, images, ierr)
  call check(ierr == VISMO_ERROR_INVALID_ARGUMENT, "a destroyed renderer is refused")

  deallocate (rho, thin, rho32)  ! arrays of the main program outlive it: LeakSanitizer counts them
  if (failures > 0) error stop 1
  print '(a)', "fortran errors: ok"
end program test_fortran_errors
