// CSV and JSON of a run: every measured figure, so that any table can be recomputed.
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/stats_json.h"
#include "writers.h"

namespace isocast::bench {
namespace {

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string history_text(const std::vector<int>& h) {
  std::string s;
  for (int n : h) {
    if (!s.empty()) s += ' ';
    s += std::to_string(n);
  }
  return s;
}

constexpr PixelClass kClasses[] = {PixelClass::Traced, PixelClass::Culled, PixelClass::Inner,
                                   PixelClass::Outline, PixelClass::LayerChange};

}  // namespace

std::string rows_csv(const Results& r) {
  std::ostringstream o;
  o.precision(10);
  o << "model,paper,backend,renderer,view,width,height,method,chosen_method,n,auto_history,reps,"
       "min_ms,"
       "median_ms,pass1_ms,pass2_ms,intersect,samples,samples_pass1,samples_pass2,samples_shading,"
       "reads,reads_pass1,reads_pass2,cell_tests,voxel_reads";
  for (PixelClass c : kClasses) o << ",pixels_" << pixel_class_name(c);
  for (PixelClass c : kClasses) o << ",samples_" << pixel_class_name(c);
  o << ",hit_pixels,covered_pixels,limit_reads,efficiency,accel_time,accel_time_median,"
       "accel_reads,skip_accel_time,skip_accel_reads,wrong_pixels,hit_miss,hit_miss_share,layer_mismatch,max_depth_steps,mean_depth_steps,"
       "max_color_error,mean_color_error,psnr_db,share_over_2,aux_s\n";
  for (const Row& x : r.rows) {
    const FrameStats& s = x.stats;
    const Fidelity& f = x.fidelity;
    o << csv_text(x.model) << "," << csv_text(x.paper) << "," << x.backend << ","
      << csv_text(x.renderer) << "," << csv_text(x.view) << "," << x.width << "," << x.height << ","
      << x.method << "," << x.chosen << "," << x.n << "," << history_text(x.auto_history) << ","
      << x.time.ms.size() << "," << x.time.min_ms << "," << x.time.median_ms << ","
      << s.pass1.time_ms << "," << s.pass2.time_ms << "," << intersect_name(s.intersect) << ","
      << s.samples() << "," << s.pass1.samples << "," << s.pass2.samples << "," << s.samples_shading
      << "," << s.reads() << "," << s.pass1.reads << "," << s.pass2.reads << "," << s.cell_tests()
      << "," << s.voxel_reads();
    for (PixelClass c : kClasses) o << "," << s.classes[int(c)].pixels;
    for (PixelClass c : kClasses) o << "," << s.classes[int(c)].samples;
    o << "," << s.hit_pixels << "," << x.covered_pixels << "," << x.limit_reads << ","
      << x.efficiency << "," << x.accel_time << "," << x.accel_time_median << "," << x.accel_reads
      << "," << x.skip_accel_time << "," << x.skip_accel_reads << "," << f.wrong_pixels << ","
      << f.hit_miss_mismatch << "," << f.hit_miss_share() << "," << f.layer_mismatch << ","
      << f.max_depth_error_steps << "," << f.mean_depth_error_steps << "," << f.max_color_error
      << "," << f.mean_color_error << ","
      << (std::isinf(f.psnr_db) ? "inf" : std::to_string(f.psnr_db)) << "," << f.share_over_2 << ","
      << (s.analysis ? s.analysis->aux.s : 0.0) << "\n";
  }
  return o.str();
}

std::string scaling_csv(const Results& r) {
  std::ostringstream o;
  o.precision(10);
  o << "axis,model,backend,width,height,dim_x,dim_y,dim_z,voxels,n,covered_pixels,baseline_ms,"
       "twopass_ms,pyramid_ms,baseline_reads,twopass_reads,pass1_reads,pass2_reads,hit_miss\n";
  for (const ScalingRow& x : r.scaling)
    o << x.axis << "," << csv_text(x.model) << "," << x.backend << "," << x.width << "," << x.height
      << "," << x.dims[0] << "," << x.dims[1] << "," << x.dims[2] << ","
      << x.dims[0] * x.dims[1] * x.dims[2] << "," << x.n << "," << x.covered_pixels << ","
      << x.baseline_ms << "," << x.twopass_ms << "," << x.pyramid_ms << "," << x.baseline_reads
      << "," << x.twopass_reads << "," << x.pass1_reads << "," << x.pass2_reads << "," << x.hit_miss
      << "\n";
  return o.str();
}

std::string peers_csv(const Results& r) {
  std::ostringstream o;
  o.precision(10);
  o << "model,view,mode,width,height,available,reason,vtk_version,renderer,min_ms,median_ms,"
       "new_iso_ms,extract_ms,triangles,mismatch_share,hit_miss,both_hit,depth_median_vox,"
       "depth_p95_vox,ours_backend,ours_method,ours_ms,ours_new_iso_ms\n";
  for (const PeerRow& x : r.peers)
    o << csv_text(x.model) << "," << csv_text(x.view) << "," << x.mode << "," << x.width << ","
      << x.height << "," << (x.available ? 1 : 0) << "," << csv_text(x.reason) << ","
      << csv_text(x.vtk_version) << "," << csv_text(x.renderer) << "," << x.min_ms << ","
      << x.median_ms << "," << x.new_iso_ms << "," << x.extract_ms << "," << x.triangles << ","
      << x.mismatch_share << "," << x.hit_miss << "," << x.both_hit << "," << x.depth_median_vox
      << "," << x.depth_p95_vox << "," << x.ours_backend << "," << csv_text(x.ours_method) << ","
      << x.ours_ms << "," << x.ours_new_iso_ms << "\n";
  return o.str();
}

std::string results_json(const Results& r) {
  nlohmann::ordered_json j;
  j["manifest"] = r.manifest;
  j["name"] = r.manifest_name;
  j["command"] = r.command;
  j["date"] = r.date;
  j["machine"] = r.machine;
  j["renderers"] = r.renderers;
  j["wall_s"] = r.wall_s;
  j["skipped"] = r.skipped;
  j["rows"] = nlohmann::ordered_json::array();
  for (const Row& x : r.rows) {
    nlohmann::ordered_json e;
    e["model"] = x.model;
    e["paper"] = x.paper;
    e["backend"] = x.backend;
    e["renderer"] = x.renderer;
    e["view"] = x.view;
    e["width"] = x.width;
    e["height"] = x.height;
    e["method"] = x.method;
    if (!x.chosen.empty()) e["chosen_method"] = x.chosen;
    e["n"] = x.n;
    if (!x.auto_history.empty()) e["auto_history"] = x.auto_history;
    e["time_ms"] = {{"all", x.time.ms}, {"min", x.time.min_ms}, {"median", x.time.median_ms}};
    e["stats"] = stats_json(x.stats);
    e["covered_pixels"] = x.covered_pixels;
    e["limit_reads"] = x.limit_reads;
    e["efficiency"] = x.efficiency;
    e["accel_time"] = x.accel_time;
    e["accel_time_median"] = x.accel_time_median;
    e["accel_reads"] = x.accel_reads;
    e["skip_accel_time"] = x.skip_accel_time;
    e["skip_accel_reads"] = x.skip_accel_reads;
    e["fidelity"] = fidelity_json(x.fidelity);
    j["rows"].push_back(e);
  }
  j["scaling"] = nlohmann::ordered_json::array();
  for (const ScalingRow& x : r.scaling)
    j["scaling"].push_back({{"axis", x.axis},
                            {"model", x.model},
                            {"backend", x.backend},
                            {"width", x.width},
                            {"height", x.height},
                            {"dims", {x.dims[0], x.dims[1], x.dims[2]}},
                            {"n", x.n},
                            {"covered_pixels", x.covered_pixels},
                            {"baseline_ms", x.baseline_ms},
                            {"twopass_ms", x.twopass_ms},
                            {"pyramid_ms", x.pyramid_ms},
                            {"baseline_reads", x.baseline_reads},
                            {"twopass_reads", x.twopass_reads},
                            {"pass1_reads", x.pass1_reads},
                            {"pass2_reads", x.pass2_reads},
                            {"hit_miss", x.hit_miss}});
  j["peers"] = nlohmann::ordered_json::array();
  for (const PeerRow& x : r.peers) {
    nlohmann::ordered_json e{{"model", x.model}, {"view", x.view},     {"mode", x.mode},
                             {"width", x.width}, {"height", x.height}, {"available", x.available}};
    if (x.available) {
      e["vtk_version"] = x.vtk_version;
      e["renderer"] = x.renderer;
      e["min_ms"] = x.min_ms;
      e["median_ms"] = x.median_ms;
      e["new_iso_ms"] = x.new_iso_ms;
      e["extract_ms"] = x.extract_ms;
      e["triangles"] = x.triangles;
      auto or_null = [](double v) {
        return v < 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
      };
      e["mismatch_share"] = or_null(x.mismatch_share);
      if (x.mismatch_share >= 0) {
        e["hit_miss"] = x.hit_miss;
        e["both_hit"] = x.both_hit;
      }
      e["depth_median_vox"] = or_null(x.depth_median_vox);
      e["depth_p95_vox"] = or_null(x.depth_p95_vox);
    } else {
      e["reason"] = x.reason;
    }
    e["ours_backend"] = x.ours_backend;
    e["ours_method"] = x.ours_method;
    e["ours_ms"] = x.ours_ms;
    e["ours_new_iso_ms"] = x.ours_new_iso_ms;
    j["peers"].push_back(e);
  }
  j["targets"] = nlohmann::ordered_json::array();
  for (const Targets& t : targets(r))
    j["targets"].push_back({{"backend", t.backend},
                            {"size", t.size},
                            {"mean_auto_accel", t.mean_auto_accel},
                            {"models", t.models},
                            {"accel_met", t.accel_met},
                            {"mean_auto_over_skipping", t.mean_auto_over_skipping},
                            {"mean_skipping_accel", t.mean_skipping_accel},
                            {"certified_wrong_pixels", t.certified_wrong_pixels},
                            {"exact_over_sampled_auto", t.exact_over_sampled_auto},
                            {"exact_over_sampled_baseline", t.exact_over_sampled_baseline},
                            {"exact_slower", t.exact_slower},
                            {"vtk", t.vtk}});
  j["sheets"] = r.sheets;
  return j.dump(2) + "\n";
}

}  // namespace isocast::bench
