// What to draw: isosurfaces, lighting, camera, image size and render options.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vismo/camera.hpp"
#include "vismo/color.hpp"
#include "vismo/colormap.hpp"
#include "vismo/image_io.hpp"
#include "vismo/transfer_function.hpp"
#include "vismo/vec3.hpp"

namespace vismo {

/// A level given by the field's statistics: mean + sigmas * standard
/// deviation over every interior node of every block of every rank (the
/// paper's Hall MHD images use mean + 4 sigma). See docs/compositing.md.
struct LevelStatistic {
  double sigmas = 0.0;
};

/// The surface where the field equals `level` (field units). A level float
/// cannot hold (beyond about 3.4e38) is refused naming its key: no node
/// vismo renders lies there.
struct Isosurface {
  double level = 0.0;
  Color color{1.0f, 0.8f, 0.3f};
  /// 1 is opaque (rays stop at the first hit); below 1 rays continue and
  /// later hits are blended front to back.
  float opacity = 1.0f;
  /// When set, `level` is computed from the field before rendering
  /// (resolve_level_statistics in vismo/statistics.hpp) and replaces this.
  std::optional<LevelStatistic> statistic = std::nullopt;
  /// Which field of each block (FieldView::name()); empty: the first one.
  std::string field = {};
};

/// Values [lo, hi] that a colormap spans.
struct ValueRange {
  double lo = 0.0;
  double hi = 1.0;
};

/// The plane through `point` (world) with normal `normal` (any length > 0).
struct Plane {
  Vec3d point;
  Vec3d normal{0, 0, 1};
};

/// A planar cut through the data, coloured by a field through a colormap.
/// Opaque slices (opacity 1) are found by intersecting each ray with the
/// plane, without marching; translucent ones are met while marching.
/// Unlit: the colour is the colormap's.
struct Slice {
  Plane plane;
  /// Which field of each block colours it; empty: the first one.
  std::string field = {};
  Colormap colormap;
  /// Absent: the field's minimum and maximum over every block (and rank).
  /// Values map to (v - lo) / (hi - lo) on the colormap, clamped; lo == hi
  /// makes a step: values above lo take the map's end, the others its start.
  std::optional<ValueRange> range = std::nullopt;
  float opacity = 1.0f;
};

/// Emission-absorption volume rendering of one field.
struct Volume {
  /// Which field of each block; empty: the first one.
  std::string field = {};
  TransferFunction transfer;
  /// Lights each sample with the gradient (headlight, as isosurfaces);
  /// costs six extra samples per step where the extinction is non-zero.
  bool shading = false;
};

/// One directional light along the camera's view axis (a headlight, the same
/// direction for every pixel): colour * (ambient + diffuse * |dot(N, L)|).
struct Lighting {
  float ambient = 0.2f;
  float diffuse = 0.8f;
};

/// Lane-ops backend that runs the kernels (see docs/backends.md).
enum class Backend { automatic, scalar, highway, ve };

/// How a crossing bracketed by two samples is located.
enum class HitRefinement {
  linear,     ///< the secant of the two samples: no extra samples
  illinois,   ///< Illinois-modified regula falsi, refine_iterations samples
  bisection,  ///< refine_iterations halvings, then the secant of the last bracket
  /// March cell by cell and solve the cubic that the trilinear interpolant
  /// is along the ray in each cell: no crossing is missed, not even two
  /// within one step or a shell thinner than a voxel. Ignores `step`. With
  /// HitCorrection::quadratic, a cell where the interpolant turns away from
  /// a level within the correction's bound is checked against the
  /// corrected interpolant, as stepping checks its grazing samples.
  exact,
};

/// How far an isosurface ray moves between samples.
enum class Stepping {
  fixed,  ///< always `step` voxels
  /// `step` voxels near a level; farther from every level, as far as the
  /// field's largest neighbour difference over the active macro cells lets
  /// it move without reaching one (never less than `step`): a leap skips
  /// no crossing, and far from the levels a ray takes fewer samples.
  /// A volume alone steps fixed at volume_step; a scene with isosurfaces
  /// and a volume takes whole multiples of `step` up to volume_step where
  /// only the volume can change the image (RenderOptions::volume_step).
  adaptive,
};

/// What moves a refined hit onto a better surface than the trilinear one.
enum class HitCorrection {
  none,  ///< the hit is the trilinear interpolant's crossing
  /// One Newton step from it onto the crossing of the quadratic-corrected
  /// interpolant (trilinear plus second differences, exact for quadratic
  /// fields; kernels/quadratic_correction.hpp): removes most of the
  /// trilinear shrinkage of small curved features (h^2 / (4 rho) on a
  /// sphere of radius rho) from the depth. 32 node reads per hit. Rays
  /// that graze a level without crossing it (within the correction's bound
  /// over the active cells) are checked against the corrected interpolant
  /// too, which finds the silhouette pixels that trilinear shrinkage loses
  /// (3-5 corrected samples per check, a few percent of the samples).
  quadratic,
};

/// How surface normals are computed at a hit.
enum class NormalMode {
  central,  ///< central differences one voxel either side: 6 samples
  forward,  ///< forward differences from the hit (whose value is the level): 3 samples
  none,     ///< no normals: every hit faces the light (flat shading)
};

/// The precision first hits of opaque isosurfaces end in. The march always
/// runs in float (the kernels are shared by every backend); where a field's
/// values are large against their variation (1e5 + 0.01 per voxel: float's
/// ulp there is 0.0078, so the float march sees the field and the level in
/// steps of about 0.8 voxel) float hits are that far off. Measured in
/// docs/accuracy.md ("Float or double hit arithmetic").
enum class HitArithmetic {
  float32,  ///< hits, normals and shading as the float march resolves them
  /// Each pixel's first hit is solved again in double precision, in the
  /// block that found it, right after that block is marched: from a bracket
  /// around the float hit along the pixel's ray (rebuilt in double from the
  /// camera), the crossing of the trilinear interpolant of the field's own
  /// values (float or double), or of the quadratic-corrected one with
  /// HitCorrection::quadratic, solved to 1e-10 voxel; then its normal
  /// (options.normals) and shading, at the solved hit (float32 shades a
  /// corrected hit at the trilinear crossing it was moved from). Per rank,
  /// before compositing; a pixel whose crossing is not bracketed within 2
  /// voxels keeps its float hit. Only for scenes whose isosurfaces are all
  /// opaque and of one field, with no volume and no translucent slice
  /// (InvalidArgument naming options.hit_arithmetic otherwise); opaque
  /// slices keep their pixels, and a hit re-solved behind one keeps its
  /// float value. Costs time per hit pixel (docs/accuracy.md).
  float64,
};

/// How a volume's transfer function is integrated over the segment between
/// two samples (docs/accuracy.md, "Step against accuracy").
enum class VolumeIntegration {
  /// preintegrated for a volume without isosurfaces (which steps by
  /// volume_step), trapezoid where isosurfaces set the step (on the mixed
  /// scene of docs/accuracy.md pre-integration costs 1.15x there at the
  /// default steps, and its RMS difference from the converged image is
  /// larger).
  automatic,
  /// Extinction by the trapezoidal rule of the two samples' extinctions,
  /// colour weighted by them: second order in the step for smooth transfer
  /// functions, first order where the sampled extinction jumps.
  trapezoid,
  /// Pre-integrated (Engel, Kraus and Ertl 2001): with the field taken as
  /// linear between the two samples, the extinction and the
  /// extinction-weighted colour are integrated exactly over the values in
  /// between, from tables of their running integrals over the value; where
  /// the two values lie within a few table cells, the trapezoidal rule.
  /// Each segment is cut at its middle and its halves blended front to
  /// back (the tables neglect self-attenuation within a segment).
  preintegrated,
};

/// RenderOptions::volume_step's value for a step chosen per frame
/// (docs/accuracy.md, "The automatic step").
inline constexpr float kAutomaticVolumeStep = 0.0f;

/// RenderOptions::block_size's value for macro cells chosen per block: 4
/// cells, and for a translucent volume alone at a step of at least two
/// voxels up to 16 where that marches few more cells (docs/performance.md,
/// "The macro cells of a volume").
inline constexpr int kAutomaticBlockSize = -1;

/// Speed/accuracy knobs of the ray caster; each is measured in docs/accuracy.md.
struct RenderOptions {
  /// Distance between samples along a ray, in voxels (index-space units).
  /// Smaller finds thinner features and costs proportionally more.
  /// [1/1024, 8]: smaller steps are refused (a render must end in bounded time).
  float step = 1.0f;
  /// The step of scenes that march a volume and no isosurface (translucent
  /// slices are met exactly at any step), in voxels: [1/1024, 8], or
  /// kAutomaticVolumeStep (0, the default), which chooses it per frame from
  /// the transfer function's steepest extinction feature and its opacity,
  /// the colormap's steepest slope and one step's optical depth, the
  /// field's gradient over the values it shows and, shaded, how fast its
  /// normals turn, alike on every rank, within [1/4, 8], and at most 1 on
  /// blocks of disjoint ownership, whose seams close at a voxel
  /// (RenderStats::step says which). It keeps within 2/255 and 0.3/255 RMS
  /// of the converged image wherever a step of 1 voxel does on the cases of
  /// docs/accuracy.md ("Robustness of the automatic step"), at a sixth of
  /// its samples on a translucent bump and closer than 1 on sharp opaque
  /// ones. A fixed step trades time ~ 1/step against the integral's error
  /// (second order for smooth transfer functions). Scenes with isosurfaces
  /// step by `step`, whose grazing rays need it, wherever an isosurface or
  /// translucent slice is within reach of the field's largest neighbour
  /// difference (or near-miss margin); with adaptive stepping they take
  /// whole multiples of it up to volume_step (automatic: chosen for the
  /// volume as above, with the trapezoidal rule) where only the volume can
  /// change the image, so every isosurface and slice crossing is met at the
  /// samples of `step` (RenderStats::volume_step says how long).
  float volume_step = kAutomaticVolumeStep;
  Stepping stepping = Stepping::adaptive;
  HitRefinement refinement = HitRefinement::illinois;
  /// Samples spent refining each crossing (illinois, bisection). [0, 16].
  int refine_iterations = 3;
  HitCorrection hit_correction = HitCorrection::quadratic;
  NormalMode normals = NormalMode::central;
  HitArithmetic hit_arithmetic = HitArithmetic::float32;
  /// Edge of the macro cells, in grid cells, whose value ranges decide where
  /// rays march (block skipping); 0 turns skipping off. [0, 1024], or
  /// kAutomaticBlockSize (the default): 4 by measurement (docs/performance.md;
  /// against 8 it saves most where many small features leave gaps, and
  /// costs a few percent where one or two big ones fill the view), and for
  /// a volume alone at a volume step of two voxels or more whose densest
  /// value takes at most 0.1 of optical depth across a voxel, the coarsest
  /// of 4, 8 and 16 whose visible macro cells hold at most 1.3 times the
  /// grid cells of 4's (long translucent runs at long steps spend more on
  /// walking between macro cells than on the samples in the extra cells).
  /// RenderStats::block_size says what a frame took.
  int block_size = kAutomaticBlockSize;
  /// A ray stops once its accumulated opacity reaches this. (0, 1].
  float opaque_threshold = 0.998f;
  /// Rays per batch (the paper's vector length). 0 lets the backend choose
  /// (256 for every backend). [0, 1024].
  int batch_size = 0;
  /// Worker threads of this rank; 0 uses every core the process may run on.
  int threads = 0;
  Backend backend = Backend::automatic;
  /// Also store first-hit world normals in the image (for accuracy studies).
  bool store_normals = false;
  /// Rows of the image rendered and composited at a time (a band): only one
  /// band's float layer (20 bytes a pixel) is alive while the frame is
  /// made, and the in-situ Renderer converts each band to the 8-bit pixels
  /// it queues. 0 renders the whole image as one band. [0, 65536]. The
  /// image is the same, bit for bit, at any value; bands trade time for
  /// memory (docs/performance.md, "In-situ memory per rank against the
  /// field"), and `render_blocks` and `render_distributed` return the whole
  /// float image whatever the value, so the default is the whole image.
  int band_rows = 0;
  /// Volumes: offsets each ray's samples by a per-pixel pseudo-random
  /// fraction of a step (deterministic: the same on every run, thread and
  /// rank), trading banding for noise.
  bool jitter = false;
  /// Volumes: the integration of the transfer function between samples.
  /// The tables of docs/accuracy.md give `automatic` with volume_step 2;
  /// not the default yet, because pre-integration changes which pixels a
  /// decomposed volume covers against the assembled grid (docs/accuracy.md).
  VolumeIntegration volume_integration = VolumeIntegration::trapezoid;
  /// Blocks of disjoint ownership (GridPlacement) with fewer than two ghost
  /// layers on a side that faces a neighbour or a periodic wrap: the field
  /// of each isosurface and of the volume is copied for the frame with the
  /// layers it lacks taken from the blocks that own those nodes (the other
  /// blocks of the call, or of every rank in render_distributed, where
  /// only the missing nodes travel), so that the central normals, hit
  /// corrections and straddling samples near its faces read what the
  /// assembled grid reads (docs/compositing.md). It costs a copy of each
  /// such block per frame (once per publish in the in-situ Renderer);
  /// false keeps the caller's arrays in place, with one-sided differences
  /// in the cells along those faces.
  bool fetch_ghost_layers = true;
};

/// A complete description of one image.
struct Scene {
  std::vector<Isosurface> isosurfaces;
  std::vector<Slice> slices;
  std::optional<Volume> volume;
  Lighting lighting;
  Color background{0, 0, 0};
  /// Absent: a default view of the field's bounding box.
  std::optional<Camera> camera;
  int width = 1024;
  int height = 512;
  RenderOptions options;
  /// Where render() writes the image (any format OpenImageIO writes); empty
  /// means it only returns it.
  std::string output;
  /// How `output` is written (PNG compression level and row filters).
  ImageWriteOptions output_options;
};

}  // namespace vismo
