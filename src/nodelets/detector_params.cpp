#include "detector_params.h"

#include <cmath>

#include <ros/ros.h>

namespace wall_building
{
namespace detector_params
{
namespace
{
vision::HsvRange hsv(const ros::NodeHandle& nh, const std::string& name)
{
  const auto v = params::vector(nh, name, 6);
  for (size_t i = 0; i < 6; ++i)
    if (!(v[i] >= 0 && v[i] <= (i < 2 ? 180 : 255)))
      throw std::runtime_error("parameter " + nh.resolveName(name) + ": [h_min, h_max, s_min, s_max, v_min, v_max] out of range");
  return vision::HsvRange{ int(v[0]), int(v[1]), int(v[2]), int(v[3]), int(v[4]), int(v[5]) };
}
}  // namespace

vision::PipelineParams load(const ros::NodeHandle& pnh)
{
  vision::PipelineParams p;
  p.ground_z = params::range(pnh, "ground_z", -100, 100);
  const ros::NodeHandle h(pnh, "hsv");
  vision::ColourTable& t = p.plate.colours;
  const std::pair<const char*, vision::HsvRange*> table[] = { { "white", &t.white }, { "red1", &t.red1 },
                                                              { "red2", &t.red2 },   { "green", &t.green },
                                                              { "blue", &t.blue },   { "orange", &t.orange } };
  for (const auto& e : table)
    *e.second = hsv(h, e.first);
  const ros::NodeHandle g(pnh, "ground"), w(pnh, "wall"), b(pnh, "depth_brick"), pl(pnh, "plate"), f(pnh, "fusion"),
      pc(pnh, "place");
  p.ground.min_pixels = int(params::range(g, "min_pixels", 1, 1e6));
  p.ground.altimeter_above = params::range(g, "altimeter_above", 0, 100);
  p.ground.altimeter_weight = params::range(g, "altimeter_weight", 0, 1);
  p.wall.above_ground = params::range(w, "above_ground", 0.1, 5);
  p.wall.pair.min_width = params::range(w, "min_width", 0.01, 2);
  p.wall.pair.max_width = params::range(w, "max_width", p.wall.pair.min_width, 2);
  p.wall.pair.length_ratio = params::range(w, "length_ratio", 0.1, 1);
  p.wall.pair.max_angle = params::range(w, "max_angle", 0.001, 1);
  p.wall.min_height = params::range(w, "min_height", 0, 10);
  p.wall.max_height = params::range(w, "max_height", p.wall.min_height, 10);
  p.wall.min_line = params::range(w, "min_line", 0.01, 10);
  p.wall.open_px = int(params::range(w, "open_px", 1, 15));
  p.wall.merge_gap = params::range(w, "merge_gap", 0, 5);
  p.depth_brick.above_ground = params::range(b, "above_ground", 0.01, 2);
  p.depth_brick.size_tol = params::range(b, "size_tol", 0.001, 1);
  p.depth_brick.open_px = int(params::range(b, "open_px", 1, 15));
  p.plate.plate_height = params::range(pl, "plate_height", 0, 2);
  p.plate.min_length = params::range(pl, "min_length", 0, 2);
  p.plate.max_length = params::range(pl, "max_length", p.plate.min_length, 2);
  p.plate.min_width = params::range(pl, "min_width", 0, 2);
  p.plate.max_width = params::range(pl, "max_width", p.plate.min_width, 2);
  p.plate.u_max_height = params::range(pl, "u_max_height", 0, 20);
  p.plate.height.enabled = params::get<bool>(pl, "layer_check", true);
  p.plate.height.max_layers = int(params::range(pl, "max_layers", 1, 7));
  p.plate.height.min_offset = params::range(pl, "layer_min_offset", 0, 20);
  p.plate.height.min_ground_px = int(params::range(pl, "layer_min_ground_px", 1, 50));
  p.plate.height.side_fraction = params::range(pl, "layer_side_fraction", 0, 1);
  p.plate.height.ground_min_s = int(params::range(pl, "ground_min_s", 0, 255));
  p.plate.height.ground_min_v = int(params::range(pl, "ground_min_v", 0, 255));
  p.fusion.match_distance = params::range(f, "match_distance", 0, 5);
  p.track_gate = params::range(pnh, "track_gate", 0.01, 10);
  p.roi_margin = params::range(pnh, "roi_margin", 0.05, 10);
  p.plate_ground_from_depth = params::get<bool>(pnh, "plate_ground_from_depth", true);
  p.depth_ground_tolerance = params::range(pnh, "depth_ground_tolerance", 0, 1);
  p.depth_ground_max_height = params::range(pnh, "depth_ground_max_height", 0, 10);
  p.place.close_px = int(params::range(pc, "close_px", 1, 31));
  p.place.erode_px = int(params::range(pc, "erode_px", 1, 31));
  p.place.wall_height = params::range(pc, "wall_height", 0, 10);
  p.place.range_bias = params::range(pc, "range_bias", 0, 0.5);
  p.place.end_gap = params::range(pc, "end_gap", 0, 1);
  p.place.mask_range = params::range(pc, "mask_range", 0, 5);
  p.place.mask_frames = int(params::range(pc, "mask_frames", 1, 1000));
  p.place.mask_tolerance = params::range(pc, "mask_tolerance", 0.001, 5);
  p.place.memory = params::range(pc, "memory", 0, 60);
  p.place.strict_unseen = params::get<bool>(pc, "strict_unseen", false);
  p.place.open_end = params::range(pc, "open_end", 0, 2);
  p.place.after_last_run = params::get<bool>(pc, "after_last_run", true);
  p.place.wall_width = params::range(pc, "wall_width", 0.05, 2);
  p.place.floor_width = params::range(pc, "floor_width", 0.05, p.place.wall_width);
  p.place.brick_width = params::range(pc, "brick_width", 0.05, p.place.floor_width);
  p.place.search_angle = params::range(pc, "search_angle", 0.01, 1.5);
  p.place.mapped_search_angle = params::range(pc, "mapped_search_angle", 0.005, 1.5);
  p.place.min_bin_px = int(params::range(pc, "min_bin_px", 1, 100));
  p.place.min_brick_bins = int(params::range(pc, "min_brick_bins", 1, 100));
  p.place.level_tolerance = params::range(pc, "level_tolerance", 0.005, 0.5 * p.place.layer_height);
  return p;
}

render::OcamParams ocam(const ros::NodeHandle& pnh)
{
  const ros::NodeHandle o(pnh, "ocam");
  render::OcamParams p;
  p.pol = params::vector(o, "pol");
  p.invpol = params::get<std::vector<double>>(o, "invpol", {});
  p.xc = params::get<double>(o, "xc");
  p.yc = params::get<double>(o, "yc");
  p.c = params::get<double>(o, "c");
  p.d = params::get<double>(o, "d");
  p.e = params::get<double>(o, "e");
  p.width = params::get<int>(o, "width");
  p.height = params::get<int>(o, "height");
  p.fov_deg = params::range(o, "fov_deg", 10, 360);
  return p;  // OcamModel validates the rest (throws std::invalid_argument naming the field)
}

#define WB_HSV(name, field)                                                                                           \
  c.name##_h_min = p.plate.colours.field.h_min;                                                                        \
  c.name##_h_max = p.plate.colours.field.h_max;                                                                        \
  c.name##_s_min = p.plate.colours.field.s_min;                                                                        \
  c.name##_s_max = p.plate.colours.field.s_max;                                                                        \
  c.name##_v_min = p.plate.colours.field.v_min;                                                                        \
  c.name##_v_max = p.plate.colours.field.v_max;
#define WB_HSV_BACK(name, field)                                                                                      \
  p.plate.colours.field = vision::HsvRange{ c.name##_h_min, c.name##_h_max, c.name##_s_min,                            \
                                            c.name##_s_max, c.name##_v_min, c.name##_v_max };

void toConfig(const vision::PipelineParams& p, DetectionConfig& c)
{
  WB_HSV(white, white) WB_HSV(red1, red1) WB_HSV(red2, red2) WB_HSV(green, green) WB_HSV(blue, blue)
  WB_HSV(orange, orange)
  c.ground_min_pixels = p.ground.min_pixels;
  c.altimeter_above = p.ground.altimeter_above;
  c.wall_above_ground = p.wall.above_ground;
  c.wall_min_width = p.wall.pair.min_width;
  c.wall_max_width = p.wall.pair.max_width;
  c.wall_min_height = p.wall.min_height;
  c.wall_max_height = p.wall.max_height;
  c.brick_above_ground = p.depth_brick.above_ground;
  c.plate_min_length = p.plate.min_length;
  c.plate_max_length = p.plate.max_length;
  c.plate_min_width = p.plate.min_width;
  c.plate_max_width = p.plate.max_width;
  c.u_max_height = p.plate.u_max_height;
  c.place_erode_px = p.place.erode_px;
  c.place_close_px = p.place.close_px;
}

void fromConfig(const DetectionConfig& c, vision::PipelineParams& p)
{
  WB_HSV_BACK(white, white) WB_HSV_BACK(red1, red1) WB_HSV_BACK(red2, red2) WB_HSV_BACK(green, green)
  WB_HSV_BACK(blue, blue) WB_HSV_BACK(orange, orange)
  p.ground.min_pixels = c.ground_min_pixels;
  p.ground.altimeter_above = c.altimeter_above;
  p.wall.above_ground = c.wall_above_ground;
  p.wall.pair.min_width = c.wall_min_width;
  p.wall.pair.max_width = c.wall_max_width;
  p.wall.min_height = c.wall_min_height;
  p.wall.max_height = c.wall_max_height;
  p.depth_brick.above_ground = c.brick_above_ground;
  p.plate.min_length = c.plate_min_length;
  p.plate.max_length = c.plate_max_length;
  p.plate.min_width = c.plate_min_width;
  p.plate.max_width = c.plate_max_width;
  p.plate.u_max_height = c.u_max_height;
  p.place.erode_px = c.place_erode_px;
  p.place.close_px = c.place_close_px;
}

wall_building::Detection toMsg(const vision::Detection& d, const std_msgs::Header& h)
{
  wall_building::Detection m;
  m.header = h;
  m.type = d.type;
  m.position.x = d.position.x();
  m.position.y = d.position.y();
  m.position.z = d.position.z();
  m.heading = d.heading;
  m.length = d.length;
  m.weight = float(d.weight);
  m.source = d.source;
  m.corrections = 0;
  return m;
}

bool modeFromRequest(const SetDetectorMode::Request& r, vision::ModeRequest& m, std::string& message)
{
  const auto brick = [](uint8_t t) { return t >= vision::TYPE_RED && t <= vision::TYPE_ORANGE; };
  m = vision::ModeRequest();
  if (r.mode > SetDetectorMode::Request::PLACE)
    message = "unknown mode " + std::to_string(r.mode);
  else if (r.mode == SetDetectorMode::Request::GRASP && !brick(r.colour))
    message = "GRASP needs colour = a BRICK_* type (1-4), got " + std::to_string(r.colour);
  else if (r.mode == SetDetectorMode::Request::PLACE && (!brick(r.carried) || r.layer < 1 || r.layer > 2 || r.channel > 3))
    message = "PLACE needs carried = a BRICK_* type, layer 1 or 2, channel 0-3";
  else if (r.mode == SetDetectorMode::Request::PLACE && r.has_heading && !std::isfinite(r.heading))
    message = "PLACE heading must be finite when has_heading is true";
  else
  {
    m.mode = vision::Mode(r.mode);
    m.colour = r.colour;
    m.channel = r.channel;
    m.layer = r.layer;
    m.carried = r.carried;
    m.has_heading = r.mode == SetDetectorMode::Request::PLACE && r.has_heading;
    m.heading = m.has_heading ? r.heading : 0.0;
    static const char* names[] = { "OFF", "SCAN", "GRASP", "PLACE" };
    message = std::string("mode ") + names[r.mode];
    return true;
  }
  return false;
}

diagnostic_msgs::DiagnosticArray diagnostics(const std::string& name, const std::array<uint64_t, DetectorCore::COUNT>& counts,
                                             Stats stats[2], const vision::ModeRequest& mode)
{
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus s;
  s.name = name;
  s.hardware_id = name;
  uint64_t rejected = 0;
  for (int i = 1; i < DetectorCore::COUNT; ++i)
    rejected += counts[i];
  s.level = rejected ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  s.message = rejected ? "inputs rejected" : "ok";
  auto kv = [&s](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue x;
    x.key = k;
    x.value = v;
    s.values.push_back(x);
  };
  kv("mode", std::to_string(int(mode.mode)));
  const char* cams[2] = { "depth", "colour" };
  for (int c = 0; c < 2; ++c)
  {
    kv(std::string(cams[c]) + " frames/s", std::to_string(stats[c].frames));
    kv(std::string(cams[c]) + " latency ms", std::to_string(stats[c].frames ? 1e3 * stats[c].time / stats[c].frames : 0.0));
    stats[c] = Stats();
  }
  for (int i = 1; i < DetectorCore::COUNT; ++i)
    kv(std::string("rejected: ") + DetectorCore::name(DetectorCore::Reject(i)), std::to_string(counts[i]));
  a.status.push_back(s);
  return a;
}

}  // namespace detector_params
}  // namespace wall_building
