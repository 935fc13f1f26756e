#include "ports/lidar_io/pipeline_config.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>

#include "core/gnss/sat_id.hpp"
#include "core/map/map_storage.hpp"
#include <sstream>

namespace skyray::ports {
namespace {

template <typename T>
bool get(const YAML::Node& n, const std::string& file, const std::string& key, T* out, ParseError* err) {
  try {
    *out = n.as<T>();
  } catch (const YAML::Exception&) {
    return fail(err, file, n.Mark().line + 1, key, "wrong type");
  }
  return true;
}

/// A satellite count in [0, max] (the correction gates).
bool get_satellites(const YAML::Node& n, const std::string& file, const std::string& key, int max, int* out,
                    ParseError* err) {
  if (!get(n, file, key, out, err)) return false;
  if (*out < 0 || *out > max)
    return fail(err, file, n.Mark().line + 1, key, "must be in [0, " + std::to_string(max) + "] satellites");
  return true;
}

}  // namespace

bool parse_pipeline_config(const std::string& yaml_text, const std::string& name, PipelineParams* params,
                           MapCapacity* cap, ParseError* err) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return fail(err, name, e.mark.line + 1, "", e.msg);
  }
  if (root.IsNull()) return true;
  if (!root.IsMap()) return fail(err, name, 1, "", "expected a mapping");
  if (root["mode"]) {
    std::string m;
    if (!get(root["mode"], name, "mode", &m, err)) return false;
    if (m == "paper") *params = PipelineParams::paper_mode();
    else if (m == "skyray") *params = PipelineParams::skyray_mode();
    else return fail(err, name, root["mode"].Mark().line + 1, "mode", "skyray or paper");
  }
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    const long line = v.Mark().line + 1;
    double d = 0.0;
    if (key == "mode") continue;
    if (key == "correction_min_redundancy") {
      if (!get_satellites(v, name, key, 20, &params->correction_min_redundancy, err)) return false;
    } else if (key == "extended_wall_min_usable") {
      if (!get(v, name, key, &params->extended_wall_min_usable, err)) return false;
    } else if (key == "extended_wall_min_los") {
      if (!get(v, name, key, &params->extended_wall_min_los, err)) return false;
    } else if (key == "correction_min_usable") {
      if (!get_satellites(v, name, key, 64, &params->correction_min_usable, err)) return false;
    } else if (key == "extended_wall_weight") {
      if (!get(v, name, key, &params->extended_wall_weight, err)) return false;
      if (!(params->extended_wall_weight > 0.0 && params->extended_wall_weight <= 1.0))
        return fail(err, name, line, key, "must be in (0, 1]");
    } else if (key == "k_w") {
      if (!get(v, name, key, &params->k_w, err)) return false;
      if (!(params->k_w > 0.0 && params->k_w <= 1.0)) return fail(err, name, line, key, "must be in (0, 1]");
    } else if (key == "systems") {
      std::string s;
      if (!get(v, name, key, &s, err)) return false;
      if (!parse_system_letters(s.c_str(), &params->spp.systems))
        return fail(err, name, line, key, "system letters from G,R,E,C,J (e.g. G,C)");
    } else if (key == "los_residual_limit_m") {
      if (!get(v, name, key, &params->los_residual_limit_m, err)) return false;
    } else if (key == "nlos_clear_residual_m") {
      if (!get(v, name, key, &params->nlos_clear_residual_m, err)) return false;
    } else if (key == "nlos_clear_min_los") {
      if (!get(v, name, key, &params->nlos_clear_min_los, err)) return false;
    } else if (key == "nlos_clear_min_freedom") {
      if (!get(v, name, key, &params->nlos_clear_min_freedom, err)) return false;
    } else if (key == "validate_corrections") {
      if (!get(v, name, key, &params->validate_corrections, err)) return false;
    } else if (key == "max_map_age_s") {
      if (!get(v, name, key, &params->max_map_age_s, err)) return false;
      if (!(params->max_map_age_s > 0.0)) return fail(err, name, line, key, "must be > 0");
    } else if (key == "min_redundant_sats") {
      if (!get(v, name, key, &params->min_redundant_sats, err)) return false;
    } else if (key == "max_delay_m") {
      if (!get(v, name, key, &params->max_delay_m, err)) return false;
    } else if (key == "elevation_mask_deg") {
      if (!get(v, name, key, &d, err)) return false;
      params->spp.elevation_mask_rad = d * 3.14159265358979323846 / 180.0;
    } else if (key == "map" && v.IsMap()) {
      MapParams& m = params->map;
      for (const auto& mk : v) {
        const std::string k = mk.first.as<std::string>();
        const YAML::Node& x = mk.second;
        bool ok = true;
        if (k == "voxel_size_m") ok = get(x, name, k, &m.voxel_size_m, err);
        else if (k == "step_m") ok = get(x, name, k, &m.step_m, err);
        else if (k == "max_distance_m") ok = get(x, name, k, &m.max_distance_m, err);
        else if (k == "count_threshold") ok = get(x, name, k, &m.count_threshold, err);
        else if (k == "lidar_height_m") ok = get(x, name, k, &m.lidar_height_m, err);
        else if (k == "ground_band_m") ok = get(x, name, k, &m.ground_band_m, err);
        else if (k == "max_range_m") ok = get(x, name, k, &m.max_range_m, err);
        else if (k == "carve_max_range_m") ok = get(x, name, k, &m.carve_max_range_m, err);
        else if (k == "carve_beams_per_frame") ok = get(x, name, k, &m.carve_beams_per_frame, err);
        else if (k == "carve_margin_m") ok = get(x, name, k, &m.carve_margin_m, err);
        else if (k == "carve_frame_stride") ok = get(x, name, k, &m.carve_frame_stride, err);
        else if (k == "carve_ego_volume") ok = get(x, name, k, &m.carve_ego_volume, err);
        else if (k == "ego_sweep_top_m") ok = get(x, name, k, &m.ego_sweep_top_m, err);
        else if (k == "ego_sweep_half_width_m") ok = get(x, name, k, &m.ego_sweep_half_width_m, err);
        else if (k == "fov_marks_observed_top") ok = get(x, name, k, &m.fov_marks_observed_top, err);
        else if (k == "fov_top_margin_voxels") ok = get(x, name, k, &m.fov_top_margin_voxels, err);
        else if (k == "unobserved_min_distance_m") ok = get(x, name, k, &m.unobserved_min_distance_m, err);
        else if (k == "unobserved_requires_grounded_column") ok = get(x, name, k, &m.unobserved_requires_grounded_column, err);
        else if (k == "grounded_column_foot_m") ok = get(x, name, k, &m.grounded_column_foot_m, err);
        else if (k == "grounded_column_max_gap_voxels") ok = get(x, name, k, &m.grounded_column_max_gap_voxels, err);
        else if (k == "grounded_column_min_travel_m") ok = get(x, name, k, &m.grounded_column_min_travel_m, err);
        else if (k == "grounded_column_travel_frames") ok = get(x, name, k, &m.grounded_column_travel_frames, err);
        else if (k == "unobserved_column_min_height_m") ok = get(x, name, k, &m.unobserved_column_min_height_m, err);
        else if (k == "unobserved_column_min_view_m") ok = get(x, name, k, &m.unobserved_column_min_view_m, err);
        else if (k == "dda_count_threshold") ok = get(x, name, k, &m.dda_count_threshold, err);
        else if (k == "march_mode") {
          std::string s;
          ok = get(x, name, k, &s, err);
          if (ok && s == "fixed_step") m.march_mode = MarchMode::kFixedStep;
          else if (ok && s == "dda") m.march_mode = MarchMode::kVoxelDda;
          else if (ok) ok = fail(err, name, x.Mark().line + 1, k, "fixed_step or dda");
        } else if (k == "unobserved_column_depth") ok = get(x, name, k, &m.unobserved_column_depth, err);
        else if (k == "clearance_accepts_unobserved") ok = get(x, name, k, &m.clearance_accepts_unobserved, err);
        else if (k == "transient_removal") ok = get(x, name, k, &m.transient_removal, err);
        else if (k == "transient_max_span_frames") ok = get(x, name, k, &m.transient_max_span_frames, err);
        else if (k == "transient_delay_frames") ok = get(x, name, k, &m.transient_delay_frames, err);
        else if (k == "transient_max_range_m") ok = get(x, name, k, &m.transient_max_range_m, err);
        else if (k == "azimuth_res_deg") ok = get(x, name, k, &m.azimuth_res_deg, err);
        else if (k == "carving") ok = get(x, name, k, &m.carving, err);
        else if (k == "motion_compensation") ok = get(x, name, k, &m.motion_compensation, err);
        else if (k == "max_point_time_s") ok = get(x, name, k, &m.max_point_time_s, err);
        else if (k == "deskew_hold_error_m") ok = get(x, name, k, &m.deskew_hold_error_m, err);
        else if (k == "unobserved_outcome") ok = get(x, name, k, &m.unobserved_outcome, err);
        else if (k == "require_facing") ok = get(x, name, k, &m.require_facing, err);
        else if (k == "specular_tolerance_deg") ok = get(x, name, k, &m.specular_tolerance_deg, err);
        else if (k == "specular_min_points") ok = get(x, name, k, &m.specular_min_points, err);
        else if (k == "reflector_extends_walls") ok = get(x, name, k, &m.reflector_extends_walls, err);
        else if (k == "extended_wall_max_tilt_deg") ok = get(x, name, k, &m.extended_wall_max_tilt_deg, err);
        else if (k == "extended_wall_depth_voxels") ok = get(x, name, k, &m.extended_wall_depth_voxels, err);
        else if (k == "clearance_column_depth_voxels") ok = get(x, name, k, &m.clearance_column_depth_voxels, err);
        else if (k == "reflector_rule" || k == "delay_model") {
          std::string s;
          ok = get(x, name, k, &s, err);
          if (ok && s == "closest") m.reflector_rule = ReflectorRule::kClosest;
          else if (ok && s == "specular") m.reflector_rule = ReflectorRule::kSpecular;
          else if (ok && s == "general") m.delay_model = DelayModel::kGeneral;
          else if (ok && s == "paper_eq6") m.delay_model = DelayModel::kPaperEq6;
          else if (ok) return fail(err, name, x.Mark().line + 1, k, "unknown value " + s);
        } else return fail(err, name, x.Mark().line + 1, "map." + k, "unknown key");
        if (!ok) return false;
      }
    } else if (key == "capacity" && v.IsMap()) {
      bool voxels_given = false;
      for (const auto& ck : v) {
        const std::string k = ck.first.as<std::string>();
        const YAML::Node& x = ck.second;
        bool ok = true;
        if (k == "frames") ok = get(x, name, k, &cap->frames, err);
        else if (k == "points_per_frame") ok = get(x, name, k, &cap->points_per_frame, err);
        else if (k == "voxels_per_frame") ok = voxels_given = get(x, name, k, &cap->voxels_per_frame, err);
        else if (k == "grid_slots") ok = get(x, name, k, &cap->grid_slots, err);
        else if (k == "brick_slots") ok = get(x, name, k, &cap->brick_slots, err);
        else return fail(err, name, x.Mark().line + 1, "capacity." + k, "unknown key");
        if (!ok) return false;
      }
      // A frame size without its voxel slot: the slot the storage would give that size by default.
      if (!voxels_given && v["points_per_frame"]) cap->voxels_per_frame = default_voxels_per_frame(cap->points_per_frame);
      if (cap->frames == 0 || cap->points_per_frame == 0 || cap->voxels_per_frame == 0)
        return fail(err, name, line, key, "capacities must be > 0");
    } else {
      return fail(err, name, line, key, "unknown key");
    }
  }
  return true;
}

bool load_pipeline_config(const std::string& path, PipelineParams* params, MapCapacity* cap, ParseError* err) {
  std::ifstream f(path);
  if (!f) return fail(err, path, 0, "", "cannot open");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_pipeline_config(ss.str(), path, params, cap, err);
}

}  // namespace skyray::ports
