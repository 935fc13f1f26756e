// `--config params.yaml` of `skyray run`: overrides of PipelineParams and the
// map capacities. Unknown keys are errors (a typo must not pass silently).
//   mode: skyray|paper   k_w: 0.1 (paper: 0.75)   max_delay_m: 150   elevation_mask_deg: 15
//   map: {voxel_size_m, step_m, lidar_height_m, ground_band_m, max_range_m,
//         carve_max_range_m, carve_beams_per_frame, max_distance_m, count_threshold, azimuth_res_deg,
//         carving, unobserved_outcome, reflector_rule: closest|specular,
//         require_facing, delay_model: general|paper_eq6}
//   capacity: {frames, points_per_frame, voxels_per_frame, grid_slots, brick_slots}
#pragma once
#include <string>

#include "core/pipeline/pipeline_params.hpp"
#include "ports/common/parse_error.hpp"
#include "ports/lidar_io/map_arena.hpp"

namespace skyray::ports {

/// Applies the YAML text on top of *params / *cap (the `mode` key, if present,
/// first resets params to that preset).
bool parse_pipeline_config(const std::string& yaml_text, const std::string& name, PipelineParams* params,
                           MapCapacity* cap, ParseError* err);
bool load_pipeline_config(const std::string& path, PipelineParams* params, MapCapacity* cap, ParseError* err);

}  // namespace skyray::ports
