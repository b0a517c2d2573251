! The Fortran module vismo: in-situ rendering through the C interface
! (vismo/vismo.h) with Fortran 2008 and ISO_C_BINDING. Every call takes an
! optional ierr, as MPI's do: present, it receives the status (VISMO_OK is
! 0) and vismo_last_error() the message; absent, a failure prints the
! message on stderr and stops the program (collective calls fail on every
! rank alike, so every rank stops). See docs/fortran.md.
module vismo
  use, intrinsic :: iso_c_binding, only: c_associated, c_char, c_double, c_f_pointer, c_int, c_int32_t, c_int64_t, &
                                         c_loc, c_null_char, c_null_ptr, c_ptr
  use, intrinsic :: iso_fortran_env, only: error_unit, int32, int64, real32, real64
  implicit none
  private

  public :: vismo_renderer, vismo_create, vismo_add_field, vismo_due, vismo_publish, vismo_close, vismo_destroy
  public :: vismo_version, vismo_last_error
  public :: VISMO_OK, VISMO_ERROR_INVALID_ARGUMENT, VISMO_ERROR_CONFIG, VISMO_ERROR_IO, VISMO_ERROR_RUNTIME
  public :: VISMO_OWNERSHIP_DISJOINT, VISMO_OWNERSHIP_SHARED_FACES

  ! The status codes of vismo.h.
  integer, parameter :: VISMO_OK = 0
  integer, parameter :: VISMO_ERROR_INVALID_ARGUMENT = 1
  integer, parameter :: VISMO_ERROR_CONFIG = 2
  integer, parameter :: VISMO_ERROR_IO = 3
  integer, parameter :: VISMO_ERROR_RUNTIME = 4

  integer(c_int), parameter :: VISMO_FLOAT32 = 1, VISMO_FLOAT64 = 2

  ! vismo.h's vismo_ownership: who renders the nodes two neighbouring blocks
  ! both hold (the ownership= of vismo_add_field).
  integer, parameter :: VISMO_OWNERSHIP_DISJOINT = 1
  integer, parameter :: VISMO_OWNERSHIP_SHARED_FACES = 2

  !> A renderer: made by vismo_create, freed by vismo_destroy.
  type :: vismo_renderer
    private
    type(c_ptr) :: handle = c_null_ptr
  end type vismo_renderer

  ! vismo.h's vismo_block, field for field.
  type, bind(c) :: c_block
    type(c_ptr) :: data = c_null_ptr
    integer(c_int) :: element_type = 0
    integer(c_int64_t) :: element_count = 0
    integer(c_int64_t) :: allocated(3) = 0
    integer(c_int32_t) :: ghost_low(3) = 0
    integer(c_int32_t) :: ghost_high(3) = 0
    real(c_double) :: origin(3) = 0
    real(c_double) :: spacing(3) = 1
  end type c_block

  ! vismo.h's vismo_block_placement, field for field.
  type, bind(c) :: c_placement
    integer(c_int64_t) :: global_offset(3) = 0
    integer(c_int64_t) :: global_dims(3) = 0
    integer(c_int32_t) :: periodic(3) = 0
    integer(c_int) :: ownership = 0
  end type c_placement

  !> Registers (or replaces) this rank's block of a field: a rank-3 real32
  !> or real64 array, x fastest, whose shape must be owned + ghosts; with
  !> global_offset= (0-based global index of the first owned node) and
  !> global_dims=, and optionally periodic= and ownership= (default
  !> VISMO_OWNERSHIP_DISJOINT), placed in the global grid.
  interface vismo_add_field
    module procedure add_field_real32, add_field_real64
  end interface vismo_add_field

  !> Whether any scene may be drawn at (step, time); step of any integer kind.
  interface vismo_due
    module procedure due_int32, due_int64
  end interface vismo_due

  !> Renders every due scene from each of its views (collective).
  interface vismo_publish
    module procedure publish_int32, publish_int64
  end interface vismo_publish

  interface
    function c_version(major, minor, patch) bind(c, name="vismo_version") result(text)
      import :: c_int, c_ptr
      integer(c_int), intent(out) :: major, minor, patch
      type(c_ptr) :: text
    end function c_version
    function c_last_error() bind(c, name="vismo_last_error") result(text)
      import :: c_ptr
      type(c_ptr) :: text
    end function c_last_error
    function c_create_from_file(path, renderer) bind(c, name="vismo_create_from_file") result(status)
      import :: c_char, c_int, c_ptr
      character(kind=c_char), intent(in) :: path(*)
      type(c_ptr), intent(out) :: renderer
      integer(c_int) :: status
    end function c_create_from_file
    function c_create_from_text(yaml, renderer) bind(c, name="vismo_create_from_text") result(status)
      import :: c_char, c_int, c_ptr
      character(kind=c_char), intent(in) :: yaml(*)
      type(c_ptr), intent(out) :: renderer
      integer(c_int) :: status
    end function c_create_from_text
    function c_create_from_file_comm(comm, path, renderer) bind(c, name="vismo_create_from_file_fortran_comm") &
        result(status)
      import :: c_char, c_int, c_ptr
      integer(c_int), value :: comm
      character(kind=c_char), intent(in) :: path(*)
      type(c_ptr), intent(out) :: renderer
      integer(c_int) :: status
    end function c_create_from_file_comm
    function c_create_from_text_comm(comm, yaml, renderer) bind(c, name="vismo_create_from_text_fortran_comm") &
        result(status)
      import :: c_char, c_int, c_ptr
      integer(c_int), value :: comm
      character(kind=c_char), intent(in) :: yaml(*)
      type(c_ptr), intent(out) :: renderer
      integer(c_int) :: status
    end function c_create_from_text_comm
    function c_add_field(renderer, name, blocks, block_count) bind(c, name="vismo_add_field") result(status)
      import :: c_block, c_char, c_int, c_ptr
      type(c_ptr), value :: renderer
      character(kind=c_char), intent(in) :: name(*)
      type(c_block), intent(in) :: blocks(*)
      integer(c_int), value :: block_count
      integer(c_int) :: status
    end function c_add_field
    function c_add_field_placed(renderer, name, blocks, placements, block_count) &
        bind(c, name="vismo_add_field_placed") result(status)
      import :: c_block, c_char, c_int, c_placement, c_ptr
      type(c_ptr), value :: renderer
      character(kind=c_char), intent(in) :: name(*)
      type(c_block), intent(in) :: blocks(*)
      type(c_placement), intent(in) :: placements(*)
      integer(c_int), value :: block_count
      integer(c_int) :: status
    end function c_add_field_placed
    function c_due(renderer, step, time, due) bind(c, name="vismo_due") result(status)
      import :: c_double, c_int, c_int64_t, c_ptr
      type(c_ptr), value :: renderer
      integer(c_int64_t), value :: step
      real(c_double), value :: time
      integer(c_int), intent(out) :: due
      integer(c_int) :: status
    end function c_due
    function c_publish(renderer, step, time, image_count) bind(c, name="vismo_publish") result(status)
      import :: c_double, c_int, c_int64_t, c_ptr
      type(c_ptr), value :: renderer
      integer(c_int64_t), value :: step
      real(c_double), value :: time
      integer(c_int), intent(out) :: image_count
      integer(c_int) :: status
    end function c_publish
    function c_close(renderer) bind(c, name="vismo_close") result(status)
      import :: c_int, c_ptr
      type(c_ptr), value :: renderer
      integer(c_int) :: status
    end function c_close
    function c_destroy(renderer) bind(c, name="vismo_destroy") result(status)
      import :: c_int, c_ptr
      type(c_ptr), value :: renderer
      integer(c_int) :: status
    end function c_destroy
    function c_strlen(text) bind(c, name="strlen") result(length)
      import :: c_ptr, c_int64_t
      type(c_ptr), value :: text
      integer(c_int64_t) :: length
    end function c_strlen
  end interface

  ! A message from a check made here rather than in the C library (an
  ! array's shape); cleared by the next failure the C library reports.
  character(len=:), allocatable :: module_message

contains

  !> The library version, "MAJOR.MINOR.PATCH".
  function vismo_version() result(text)
    character(len=:), allocatable :: text
    integer(c_int) :: major, minor, patch
    text = from_c_string(c_version(major, minor, patch))
  end function vismo_version

  !> The message of the last failed call.
  function vismo_last_error() result(text)
    character(len=:), allocatable :: text
    if (allocated(module_message)) then
      text = module_message
    else
      text = from_c_string(c_last_error())
    end if
  end function vismo_last_error

  !> Makes a renderer from a YAML file (`file`, re-read when it changes) or
  !> YAML text (`text`): exactly one of the two. With `comm` (an integer
  !> communicator of `use mpi`, or comm%MPI_VAL of `use mpi_f08`) it is
  !> collective over it; without, one process.
  subroutine vismo_create(renderer, file, text, comm, ierr)
    type(vismo_renderer), intent(out) :: renderer
    character(len=*), intent(in), optional :: file, text
    integer, intent(in), optional :: comm
    integer, intent(out), optional :: ierr
    integer(c_int) :: status
    if (present(file) .eqv. present(text)) then
      call fail_here(VISMO_ERROR_INVALID_ARGUMENT, "vismo_create: give exactly one of file= and text=", ierr)
      return
    end if
    if (present(file) .and. present(comm)) then
      status = c_create_from_file_comm(int(comm, c_int), to_c_string(file), renderer%handle)
    else if (present(file)) then
      status = c_create_from_file(to_c_string(file), renderer%handle)
    else if (present(comm)) then
      status = c_create_from_text_comm(int(comm, c_int), to_c_string(text), renderer%handle)
    else
      status = c_create_from_text(to_c_string(text), renderer%handle)
    end if
    call report(status, "vismo_create", ierr)
  end subroutine vismo_create

  subroutine add_field_real32(renderer, name, array, owned, origin, spacing, ghosts, ghost_low, ghost_high, &
                             global_offset, global_dims, periodic, ownership, ierr)
    type(vismo_renderer), intent(in) :: renderer
    character(len=*), intent(in) :: name
    real(real32), intent(in), target :: array(:, :, :)
    integer, intent(in) :: owned(3)
    real(real64), intent(in) :: origin(3), spacing(3)
    integer, intent(in), optional :: ghosts, ghost_low(3), ghost_high(3), global_offset(3), global_dims(3), ownership
    logical, intent(in), optional :: periodic(3)
    integer, intent(out), optional :: ierr
    type(c_block) :: block
    block%element_type = VISMO_FLOAT32
    if (size(array) > 0 .and. is_contiguous(array)) block%data = c_loc(array)
    call add_block(renderer, name, shape(array, int64), is_contiguous(array), block, owned, origin, spacing, &
                   ghosts, ghost_low, ghost_high, global_offset, global_dims, periodic, ownership, ierr)
  end subroutine add_field_real32

  subroutine add_field_real64(renderer, name, array, owned, origin, spacing, ghosts, ghost_low, ghost_high, &
                             global_offset, global_dims, periodic, ownership, ierr)
    type(vismo_renderer), intent(in) :: renderer
    character(len=*), intent(in) :: name
    real(real64), intent(in), target :: array(:, :, :)
    integer, intent(in) :: owned(3)
    real(real64), intent(in) :: origin(3), spacing(3)
    integer, intent(in), optional :: ghosts, ghost_low(3), ghost_high(3), global_offset(3), global_dims(3), ownership
    logical, intent(in), optional :: periodic(3)
    integer, intent(out), optional :: ierr
    type(c_block) :: block
    block%element_type = VISMO_FLOAT64
    if (size(array) > 0 .and. is_contiguous(array)) block%data = c_loc(array)
    call add_block(renderer, name, shape(array, int64), is_contiguous(array), block, owned, origin, spacing, &
                   ghosts, ghost_low, ghost_high, global_offset, global_dims, periodic, ownership, ierr)
  end subroutine add_field_real64

  ! Checks the array against the declared owned nodes and ghosts, completes
  ! `block` (data and type already set) and registers it, placed in the
  ! global grid when global_offset= and global_dims= are given.
  subroutine add_block(renderer, name, array_shape, contiguous, block, owned, origin, spacing, ghosts, ghost_low, &
                       ghost_high, global_offset, global_dims, periodic, ownership, ierr)
    type(vismo_renderer), intent(in) :: renderer
    character(len=*), intent(in) :: name
    integer(int64), intent(in) :: array_shape(3)
    logical, intent(in) :: contiguous
    type(c_block), intent(inout) :: block
    integer, intent(in) :: owned(3)
    real(real64), intent(in) :: origin(3), spacing(3)
    integer, intent(in), optional :: ghosts, ghost_low(3), ghost_high(3), global_offset(3), global_dims(3), ownership
    logical, intent(in), optional :: periodic(3)
    integer, intent(out), optional :: ierr
    integer :: low(3), high(3)
    if (present(ghosts) .and. (present(ghost_low) .or. present(ghost_high))) then
      call fail_here(VISMO_ERROR_INVALID_ARGUMENT, "vismo_add_field: field '" // name // &
                     "': give ghosts= or ghost_low=/ghost_high=, not both", ierr)
      return
    end if
    low = 0
    high = 0
    if (present(ghosts)) then
      low = ghosts
      high = ghosts
    end if
    if (present(ghost_low)) low = ghost_low
    if (present(ghost_high)) high = ghost_high
    if (.not. contiguous) then
      call fail_here(VISMO_ERROR_INVALID_ARGUMENT, "vismo_add_field: field '" // name // &
                     "' is not contiguous (pass the whole array, not a strided section)", ierr)
      return
    end if
    if (any(array_shape /= int(owned + low + high, int64))) then
      call fail_here(VISMO_ERROR_INVALID_ARGUMENT, "vismo_add_field: field '" // name // "' has shape " // &
                     extents_text(int(array_shape), "x") // ", but owned nodes " // extents_text(owned, "x") // &
                     " with ghosts " // extents_text(low, "/") // " below and " // extents_text(high, "/") // &
                     " above make " // extents_text(owned + low + high, "x"), ierr)
      return
    end if
    block%element_count = product(array_shape)
    block%allocated = array_shape
    block%ghost_low = int(low, c_int32_t)
    block%ghost_high = int(high, c_int32_t)
    block%origin = origin
    block%spacing = spacing
    if (.not. (present(global_offset) .or. present(global_dims) .or. present(periodic) .or. present(ownership))) then
      call report(c_add_field(renderer%handle, to_c_string(name), [block], 1_c_int), "vismo_add_field", ierr)
    else if (present(global_offset) .and. present(global_dims)) then
      call report(c_add_field_placed(renderer%handle, to_c_string(name), [block], &
                                     [placement_of(global_offset, global_dims, periodic, ownership)], 1_c_int), &
                  "vismo_add_field", ierr)
    else
      call fail_here(VISMO_ERROR_INVALID_ARGUMENT, "vismo_add_field: field '" // name // &
                     "': a placement needs both global_offset= and global_dims= (periodic= and ownership= " // &
                     "are optional)", ierr)
    end if
  end subroutine add_block

  ! The C placement of vismo_add_field's arguments: no axis periodic and
  ! disjoint ownership unless given. The C library checks the values.
  type(c_placement) function placement_of(global_offset, global_dims, periodic, ownership) result(placement)
    integer, intent(in) :: global_offset(3), global_dims(3)
    logical, intent(in), optional :: periodic(3)
    integer, intent(in), optional :: ownership
    placement%global_offset = global_offset
    placement%global_dims = global_dims
    placement%ownership = VISMO_OWNERSHIP_DISJOINT
    if (present(ownership)) placement%ownership = int(ownership, c_int)
    if (present(periodic)) placement%periodic = merge(1_c_int32_t, 0_c_int32_t, periodic)
  end function placement_of

  logical function due_int32(renderer, step, time, ierr) result(due)
    type(vismo_renderer), intent(in) :: renderer
    integer(int32), intent(in) :: step
    real(real64), intent(in) :: time
    integer, intent(out), optional :: ierr
    due = due_int64(renderer, int(step, int64), time, ierr)
  end function due_int32

  logical function due_int64(renderer, step, time, ierr) result(due)
    type(vismo_renderer), intent(in) :: renderer
    integer(int64), intent(in) :: step
    real(real64), intent(in) :: time
    integer, intent(out), optional :: ierr
    integer(c_int) :: answer
    answer = 0
    call report(c_due(renderer%handle, int(step, c_int64_t), real(time, c_double), answer), "vismo_due", ierr)
    due = answer /= 0
  end function due_int64

  subroutine publish_int32(renderer, step, time, images, ierr)
    type(vismo_renderer), intent(in) :: renderer
    integer(int32), intent(in) :: step
    real(real64), intent(in) :: time
    integer, intent(out), optional :: images, ierr
    call publish_int64(renderer, int(step, int64), time, images, ierr)
  end subroutine publish_int32

  !> `images`, when present, receives how many images the publish made.
  subroutine publish_int64(renderer, step, time, images, ierr)
    type(vismo_renderer), intent(in) :: renderer
    integer(int64), intent(in) :: step
    real(real64), intent(in) :: time
    integer, intent(out), optional :: images, ierr
    integer(c_int) :: count
    count = 0
    call report(c_publish(renderer%handle, int(step, c_int64_t), real(time, c_double), count), "vismo_publish", ierr)
    if (present(images)) images = count
  end subroutine publish_int64

  !> Waits until every queued image is written (collective).
  subroutine vismo_close(renderer, ierr)
    type(vismo_renderer), intent(in) :: renderer
    integer, intent(out), optional :: ierr
    call report(c_close(renderer%handle), "vismo_close", ierr)
  end subroutine vismo_close

  !> Waits for pending output and frees the renderer (collective).
  subroutine vismo_destroy(renderer, ierr)
    type(vismo_renderer), intent(inout) :: renderer
    integer, intent(out), optional :: ierr
    integer(c_int) :: status
    status = c_destroy(renderer%handle)
    renderer%handle = c_null_ptr
    call report(status, "vismo_destroy", ierr)
  end subroutine vismo_destroy

  ! Hands a C status to the caller: into ierr, or, without one, a failure
  ! is printed and stops the program.
  subroutine report(status, call_name, ierr)
    integer(c_int), intent(in) :: status
    character(len=*), intent(in) :: call_name
    integer, intent(out), optional :: ierr
    if (status /= VISMO_OK .and. allocated(module_message)) deallocate (module_message)
    if (present(ierr)) then
      ierr = int(status)
    else if (status /= VISMO_OK) then
      write (error_unit, '(a, i0, a)') "vismo: " // call_name // " failed with status ", status, ": " // &
        from_c_string(c_last_error())
      error stop 1
    end if
  end subroutine report

  ! A failure found here, before the C library was called.
  subroutine fail_here(status, message, ierr)
    integer, intent(in) :: status
    character(len=*), intent(in) :: message
    integer, intent(out), optional :: ierr
    module_message = message
    if (present(ierr)) then
      ierr = status
    else
      write (error_unit, '(a)') "vismo: " // message
      error stop 1
    end if
  end subroutine fail_here

  ! "12x10x8" (separator "x") or "1/1/0".
  function extents_text(extents, separator) result(text)
    integer, intent(in) :: extents(3)
    character(len=1), intent(in) :: separator
    character(len=:), allocatable :: text
    character(len=64) :: buffer
    write (buffer, '(i0, a, i0, a, i0)') extents(1), separator, extents(2), separator, extents(3)
    text = trim(buffer)
  end function extents_text

  function to_c_string(text) result(c_text)
    character(len=*), intent(in) :: text
    character(kind=c_char, len=len(text) + 1) :: c_text
    c_text = text // c_null_char
  end function to_c_string

  function from_c_string(pointer) result(text)
    type(c_ptr), intent(in) :: pointer
    character(len=:), allocatable :: text
    character(kind=c_char), pointer :: chars(:)
    integer(int64) :: i, length
    if (.not. c_associated(pointer)) then
      text = ""
      return
    end if
    length = c_strlen(pointer)
    call c_f_pointer(pointer, chars, [length])
    allocate (character(len=length) :: text)
    do i = 1, length
      text(i:i) = chars(i)
    end do
  end function from_c_string

end module vismo
