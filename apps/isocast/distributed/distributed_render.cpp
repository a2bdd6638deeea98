#include "distributed/distributed_render.h"

#include "isocast/error.h"

#ifdef ISOCAST_HAS_MPI
#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "distributed/direct_send.h"
#include "distributed/mpi_session.h"
#include "isocast/adaptive.h"
#include "isocast/builtin.h"
#include "isocast/distributed.h"
#include "volume_source.h"
#endif

namespace isocast::cli {

#ifndef ISOCAST_HAS_MPI

bool have_mpi() { return false; }

int run_distributed(const DistributedJob&) {
  throw InputError("--distributed: this isocast was built without MPI (install Debian's "
                   "libopenmpi-dev and openmpi-bin, then rebuild)");
}

#else

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The volume's box `box` (a one-voxel box: its header), from the file or the built-in.
BuiltinVolume open_box(const DistributedJob& job, const VoxelBox& box) {
  if (const auto name = builtin_name(job.volume_spec))
    return make_builtin(*name, job.builtin_size, 0, box);
  LoadOptions load = job.load;
  load.region = box;
  BuiltinVolume b;
  b.volume = load_volume(job.volume_spec, load);
  return b;
}

// What each rank reports, gathered to rank 0 as plain bytes.
struct RankStats {
  double read_ms = 0, render_ms = 0, pyramid_ms = 0, composite_ms = 0, peak_rss_mb = 0;
  std::uint64_t voxels = 0, samples = 0, voxel_reads = 0, cell_tests = 0, cells = 0,
                hit_pixels = 0, bytes_sent = 0;
  std::int64_t brick_origin[3] = {0, 0, 0}, brick_size[3] = {0, 0, 0};
  int n = 0, frames = 0;
  Method method = Method::TwoPass;  // the last frame's (the controller may take the baseline)
};

nlohmann::json rank_json(int rank, const RankStats& r) {
  return {{"rank", rank},
          {"brick_origin", {r.brick_origin[0], r.brick_origin[1], r.brick_origin[2]}},
          {"brick_size", {r.brick_size[0], r.brick_size[1], r.brick_size[2]}},
          {"voxels", r.voxels},
          {"read_ms", r.read_ms},
          {"render_ms", r.render_ms},
          {"pyramid_ms", r.pyramid_ms},
          {"method", method_name(r.method)},
          {"n", r.n},
          {"frames", r.frames},
          {"samples", r.samples},
          {"voxel_reads", r.voxel_reads},
          {"cell_tests", r.cell_tests},
          {"skip_cells_visited", r.cells},
          {"hit_pixels", r.hit_pixels},
          {"composite_ms", r.composite_ms},
          {"bytes_sent", r.bytes_sent},
          {"peak_rss_mb", r.peak_rss_mb}};
}

// The job's totals: work and bytes summed, the slowest rank's render, pyramid and compositing
// times.
struct Totals {
  std::uint64_t samples = 0, voxel_reads = 0, cell_tests = 0, bytes_sent = 0;
  double render_ms = 0, pyramid_ms = 0, composite_ms = 0;
};
Totals totals_of(const std::vector<RankStats>& ranks) {
  Totals t;
  for (const RankStats& r : ranks) {
    t.samples += r.samples;
    t.voxel_reads += r.voxel_reads;
    t.cell_tests += r.cell_tests;
    t.bytes_sent += r.bytes_sent;
    t.render_ms = std::max(t.render_ms, r.render_ms);
    t.pyramid_ms = std::max(t.pyramid_ms, r.pyramid_ms);
    t.composite_ms = std::max(t.composite_ms, r.composite_ms);
  }
  return t;
}

void print_table(const std::vector<RankStats>& ranks, const Camera& camera, double total_ms,
                 const std::string& source, const char* intersect, const std::string& out) {
  std::printf("%-5s %-28s %9s %10s %-12s %14s %12s %10s %10s %10s\n", "rank",
              "brick (voxels, with ghosts)", "read ms", "render ms", "method", "voxel reads",
              "cell tests", "comp. ms", "sent MB", "peak MB");
  for (std::size_t r = 0; r < ranks.size(); ++r) {
    const RankStats& s = ranks[r];
    char brick[64];
    std::snprintf(brick, sizeof brick, "%lldx%lldx%lld at %lld,%lld,%lld",
                  (long long)s.brick_size[0], (long long)s.brick_size[1],
                  (long long)s.brick_size[2], (long long)s.brick_origin[0],
                  (long long)s.brick_origin[1], (long long)s.brick_origin[2]);
    // The last frame's: the adaptive controller may have taken the baseline.
    char method[16];
    std::snprintf(method, sizeof method, s.method == Method::TwoPass ? "%s n=%d" : "%s",
                  method_name(s.method), s.n);
    std::printf("%-5zu %-28s %9.1f %10.1f %-12s %14llu %12llu %10.1f %10.2f %10.0f\n", r, brick,
                s.read_ms, s.render_ms, method, (unsigned long long)s.voxel_reads,
                (unsigned long long)s.cell_tests, s.composite_ms, double(s.bytes_sent) / 1e6,
                s.peak_rss_mb);
  }
  const Totals t = totals_of(ranks);
  std::printf("%s: %dx%d on %zu ranks, %s, %llu voxel reads, render %.1f ms (slowest rank), "
              "compositing %.1f ms, %.2f MB sent, %.1f ms in all -> %s\n",
              source.c_str(), camera.width, camera.height, ranks.size(), intersect,
              (unsigned long long)t.voxel_reads, t.render_ms, t.composite_ms,
              double(t.bytes_sent) / 1e6, total_ms, out.c_str());
}

// One rank's whole job.
int run_rank(MpiSession& mpi, const DistributedJob& job) {
  const auto start = std::chrono::steady_clock::now();
  const int rank = mpi.rank(), ranks = mpi.size();
  RenderSettings settings = job.settings;
  Camera camera;
  Volume header;
  BrickSplit split;
  // The header: the whole volume's geometry, from a one-voxel brick; the split and the camera
  // follow from it alike on every rank.
  mpi.all([&] {
    BuiltinVolume b = open_box(job, {{0, 0, 0}, {1, 1, 1}});
    header = std::move(b.volume);
    if (settings.surfaces.empty()) settings.surfaces = b.surfaces;
    if (settings.surfaces.empty())
      throw InputError("--distributed needs --iso for a volume file: no rank holds the whole "
                       "volume's histogram to suggest one");
    split = split_bricks(header.full_dims(), ranks);
    camera = make_orbit_camera(header, job.camera);
    settings.part = split.bricks[rank].part;
  });
  const double step = resolve_step(header, settings);
  const VoxelBox box = part_voxels(header, *settings.part, step);

  RankStats mine;
  for (int a = 0; a < 3; ++a) {
    mine.brick_origin[a] = box.origin[a];
    mine.brick_size[a] = box.size[a];
  }
  mine.voxels = std::uint64_t(box.size[0] * box.size[1] * box.size[2]);
  Volume brick;
  mpi.all([&] {
    const auto t0 = std::chrono::steady_clock::now();
    brick = open_box(job, box).volume;
    mine.read_ms = ms_since(t0);
  });

  Frame frame;
  mpi.all([&] {
    const auto t0 = std::chrono::steady_clock::now();
    auto renderer = make_cpu_renderer(job.cpu);
    if (job.n_auto && settings.method == Method::TwoPass) {
      ControllerParams controller;
      controller.choose_method = job.choose_method;
      AdaptiveRenderer adaptive(*renderer, controller);
      frame = adaptive.settle(brick, camera, settings, job.auto_frames, nullptr,
                              [&](const Frame& f) {
                                ++mine.frames;
                                mine.pyramid_ms += f.stats.skip_build_ms;
                              });
    } else {
      frame = renderer->render(brick, camera, settings);
    }
    ++mine.frames;
    mine.pyramid_ms += frame.stats.skip_build_ms;
    mine.render_ms = ms_since(t0);
    mine.n = frame.stats.n;
    mine.method = frame.stats.method;
    mine.samples = frame.stats.samples();
    mine.voxel_reads = frame.stats.voxel_reads();
    mine.cell_tests = frame.stats.cell_tests();
    mine.cells = frame.stats.skip_cells_visited;
    mine.hit_pixels = frame.stats.hit_pixels;
  });

  const std::vector<int> order = visibility_order(split, header, camera);
  CompositeResult composed;
  mpi.all([&] {
    composed = composite_direct_send(mpi, part_pixels(frame), order, camera.width,
                                     camera.height, settings.background);
    mine.composite_ms = composed.ms;
    mine.bytes_sent = composed.bytes_sent;
  });

  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  mine.peak_rss_mb = double(usage.ru_maxrss) / 1024;  // kB on Linux
  std::vector<RankStats> all(rank == 0 ? ranks : 0);
  MPI_Gather(&mine, sizeof(RankStats), MPI_BYTE, all.data(), sizeof(RankStats), MPI_BYTE, 0,
             MPI_COMM_WORLD);
  mpi.all([&] {
    if (rank != 0) return;
    write_image(job.out, composed.frame.color);
    if (!job.depth.empty()) write_depth(job.depth, composed.frame.depth);
    const double total_ms = ms_since(start);
    print_table(all, camera, total_ms, header.source, intersect_name(settings.intersect), job.out);
    if (job.stats.empty()) return;
    nlohmann::json ranks_json = nlohmann::json::array();
    for (int r = 0; r < ranks; ++r) ranks_json.push_back(rank_json(r, all[r]));
    const Totals t = totals_of(all);
    std::uint64_t hits = 0;
    for (auto l : composed.frame.layer.pixels) hits += l != kMissLayer;
    const nlohmann::json j = {
        {"volume", header.source},
        {"width", camera.width},
        {"height", camera.height},
        {"ranks", ranks},
        {"intersect", intersect_name(settings.intersect)},
        {"compositing", "direct send"},
        {"order", order},
        {"total", {{"samples", t.samples},
                   {"voxel_reads", t.voxel_reads},
                   {"cell_tests", t.cell_tests},
                   {"render_ms", t.render_ms},
                   {"pyramid_ms", t.pyramid_ms},
                   {"composite_ms", t.composite_ms},
                   {"bytes_sent", t.bytes_sent},
                   {"hit_pixels", hits},
                   {"time_ms", total_ms}}},
        {"per_rank", ranks_json}};
    write_text(job.stats, j.dump(2) + "\n");
  });
  return 0;
}

}  // namespace

bool have_mpi() { return true; }

int run_distributed(const DistributedJob& job) {
  MpiSession mpi;
  try {
    return run_rank(mpi, job);
  } catch (const RankFailure&) {
    return 2;  // every rank has printed the message (MpiSession::all)
  }
}

#endif

}  // namespace isocast::cli
