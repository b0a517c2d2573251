// The Highway backend's table, and the parts of it its other translation
// units define (each dispatches per call to the best target of this CPU).
#pragma once

#include <memory>

#include "backends.hpp"

namespace vismo::detail {

/// The Highway backend (registered by the generated backend registry).
const BackendOps& highway_backend_ops();

// Defined in ray_setup.cc, active_runs.cc, survey_row.cc, visible_gradient_row.cc,
// visible_normal_turn_row.cc and scene_marcher_highway.cc, for highway_backend_ops() alone.
RowRaySetup highway_row_ray_setup();
LatticeRowSetup highway_lattice_row_setup();
SliceRowSetup highway_slice_row_setup();
ActiveRunSearch highway_active_run_search();
SurveyRowsFloat highway_survey_rows();
BoxDifferencesFloat highway_box_differences();
VisibleGradientRowFloat highway_visible_gradient_row();
VisibleNormalTurnRowFloat highway_visible_normal_turn_row();
std::unique_ptr<Marcher> make_highway_scene_marcher_dispatched(int batch_size);

}  // namespace vismo::detail
