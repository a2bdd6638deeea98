// The Markdown tables: the paper's Table 1 (acceleration against n, one row per model) with the
// fidelity beside it, per backend and image size; voxel reads; auto and efficiency; exact
// against sampled; the targets;
// scaling; peers. Per model and n a cell is the mean over the views (fidelity: the worst view).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "writers.h"

namespace isocast::bench {
namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string size_text(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

// The rows of one backend and image size, by model (in run order) and configuration.
struct Group {
  std::string backend, size;
  std::vector<std::string> models;
  std::vector<int> ns;
  std::map<std::string, std::string> paper;
  // model -> "baseline" | "n=K" | "auto" -> rows (one per view)
  std::map<std::string, std::map<std::string, std::vector<const Row*>>> cells;
};

std::string key_of(const Row& r) {
  return r.method == "twopass" ? "n=" + std::to_string(r.n) : r.method;
}

std::vector<Group> groups(const Results& r) {
  std::vector<Group> out;
  for (const Row& x : r.rows) {
    const std::string size = size_text(x.width, x.height);
    auto g = std::find_if(out.begin(), out.end(),
                          [&](const Group& y) { return y.backend == x.backend && y.size == size; });
    if (g == out.end()) {
      out.push_back({x.backend, size, {}, {}, {}, {}});
      g = out.end() - 1;
    }
    if (std::find(g->models.begin(), g->models.end(), x.model) == g->models.end())
      g->models.push_back(x.model);
    if (x.method == "twopass" && std::find(g->ns.begin(), g->ns.end(), x.n) == g->ns.end())
      g->ns.push_back(x.n);
    g->paper[x.model] = x.paper;
    g->cells[x.model][key_of(x)].push_back(&x);
  }
  return out;
}

template <class F>
double mean(const std::vector<const Row*>& rows, F f) {
  double s = 0;
  for (const Row* x : rows) s += f(*x);
  return rows.empty() ? 0 : s / double(rows.size());
}

template <class F>
double worst(const std::vector<const Row*>& rows, F f) {
  double s = 0;
  for (const Row* x : rows) s = std::max(s, f(*x));
  return s;
}

double min_psnr(const std::vector<const Row*>& rows) {
  double p = INFINITY;
  for (const Row* x : rows) p = std::min(p, x->fidelity.psnr_db);
  return p;
}

std::string psnr_text(double p) {
  return std::isinf(p) ? "identical" : fmt("%.1f", p);
}

std::string views_of(const Group& g) {
  std::string v;
  for (const Row* x : g.cells.at(g.models.front()).at("baseline"))
    v += (v.empty() ? "" : ", ") + x->view;
  return v;
}

// One table with a column per configuration: the skipping baseline, each n, auto and the
// paper's method, where the run has them; `cell` formats the rows of one model and config.
template <class Cell>
void n_table(std::ostringstream& o, const Group& g, const std::string& title, Cell cell,
             bool with_mean, bool with_skipping = true) {
  const auto& first = g.cells.at(g.models.front());
  std::vector<std::pair<std::string, std::string>> cols;  // key, header
  if (with_skipping && first.count("skipping")) cols.push_back({"skipping", "skipping baseline"});
  for (int n : g.ns) cols.push_back({"n=" + std::to_string(n), "n=" + std::to_string(n)});
  if (first.count("auto")) cols.push_back({"auto", "auto"});
  if (first.count("paper")) cols.push_back({"paper", "paper's method, auto"});
  o << title << "\n\n| model | paper's model |";
  for (const auto& c : cols) o << " " << c.second << " |";
  o << "\n|---|---|";
  for (std::size_t i = 0; i < cols.size(); ++i) o << "---|";
  o << "\n";
  std::vector<double> sums(cols.size(), 0);
  for (const std::string& m : g.models) {
    const auto& c = g.cells.at(m);
    o << "| " << m << " | " << g.paper.at(m) << " |";
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const auto it = c.find(cols[i].first);
      o << " " << (it == c.end() ? "" : cell(it->second, sums[i])) << " |";
    }
    o << "\n";
  }
  if (with_mean) {
    o << "| **mean** | |";
    for (double sum : sums) o << " **" << fmt("%.2f", sum / double(g.models.size())) << "** |";
    o << "\n";
  }
  o << "\n";
}

// A table cell: the mean over views of a row's figure, added to the column's sum.
auto mean_cell(double Row::*figure) {
  return [figure](const std::vector<const Row*>& rows, double& sum) {
    const double v = mean(rows, [figure](const Row& x) { return x.*figure; });
    sum += v;
    return fmt("%.2f", v);
  };
}

// The mean over models of f over the rows of config `key` (and how many models have it).
template <class F>
double model_mean(const Group& g, const std::string& key, F f, int* models = nullptr) {
  double sum = 0;
  int k = 0;
  for (const std::string& m : g.models) {
    const auto& c = g.cells.at(m);
    if (!c.count(key)) continue;
    sum += mean(c.at(key), f);
    ++k;
  }
  if (models) *models = k;
  return k ? sum / k : 0;
}

// Exact against sampled, per model: times, voxel reads per pixel, and what sampling gets wrong
// against the exact image (the reference of every row).
void exact_table(std::ostringstream& o, const Group& g) {
  const auto& first = g.cells.at(g.models.front());
  if (!first.count("sampled baseline")) return;
  const bool has_auto = first.count("auto") && first.count("sampled auto");
  o << "**Exact against sampled** (backend " << g.backend << ", " << g.size << ", views "
    << views_of(g)
    << "; ms the fastest repetition, reads/px the voxel values fetched per pixel, a sample "
       "counting 8; wrong px against the exact image)\n\n"
       "| model | sampled baseline ms | reads/px | wrong px (missed / too deep) | exact baseline ms "
       "| reads/px | exact skipping ms |";
  if (has_auto)
    o << " sampled auto ms | reads/px | exact auto ms | reads/px | sampled auto / exact auto | "
         "sampled baseline / exact auto | exact skipping / exact auto |";
  o << "\n|---|---|---|---|---|---|---|" << (has_auto ? "---|---|---|---|---|---|---|" : "")
    << "\n";
  auto ms = [](const std::vector<const Row*>& rows) {
    return mean(rows, [](const Row& x) { return x.time.min_ms; });
  };
  auto rpp = [](const std::vector<const Row*>& rows) {
    return fmt("%.1f", mean(rows, [](const Row& x) {
                 return double(x.stats.voxel_reads()) / (double(x.width) * x.height);
               }));
  };
  double sums[3] = {0, 0, 0};
  for (const std::string& m : g.models) {
    const auto& c = g.cells.at(m);
    const auto& sb = c.at("sampled baseline");
    const auto& eb = c.at("baseline");
    o << "| " << m << " | " << fmt("%.1f", ms(sb)) << " | " << rpp(sb) << " | "
      << fmt("%.0f", worst(sb, [](const Row& x) { return double(x.fidelity.wrong_pixels); }))
      << " ("
      << fmt("%.0f", worst(sb, [](const Row& x) { return double(x.fidelity.hit_miss_mismatch); }))
      << " / "
      << fmt("%.0f", worst(sb, [](const Row& x) { return double(x.fidelity.depth_mismatch); }))
      << ") | " << fmt("%.1f", ms(eb)) << " | " << rpp(eb) << " | "
      << fmt("%.1f", ms(c.at("skipping"))) << " |";
    if (has_auto) {
      const auto& sa = c.at("sampled auto");
      const auto& ea = c.at("auto");
      const double a = ms(ea);
      const double r[3] = {ms(sa) / a, ms(sb) / a, ms(c.at("skipping")) / a};
      for (int i = 0; i < 3; ++i) sums[i] += r[i];
      o << " " << fmt("%.1f", ms(sa)) << " | " << rpp(sa) << " | " << fmt("%.1f", a) << " | "
        << rpp(ea) << " | " << fmt("%.2f", r[0]) << " | " << fmt("%.2f", r[1]) << " | "
        << fmt("%.2f", r[2]) << " |";
    }
    o << "\n";
  }
  if (has_auto) {
    const double k = double(g.models.size());
    o << "| **mean** | | | | | | | | | | | **" << fmt("%.2f", sums[0] / k) << "** | **"
      << fmt("%.2f", sums[1] / k) << "** | **" << fmt("%.2f", sums[2] / k) << "** |\n";
  }
  o << "\n";
}

}  // namespace

std::vector<Targets> targets(const Results& r) {
  std::vector<Targets> out;
  const std::vector<Group> gs = groups(r);
  for (const Group& g : gs) {
    // The largest image size of this backend.
    int pixels = 0;
    for (const Group& h : gs)
      if (h.backend == g.backend) {
        int w = 0, hh = 0;
        std::sscanf(h.size.c_str(), "%dx%d", &w, &hh);
        pixels = std::max(pixels, w * hh);
      }
    int w = 0, h = 0;
    std::sscanf(g.size.c_str(), "%dx%d", &w, &h);
    if (w * h != pixels) continue;
    Targets t;
    t.backend = g.backend;
    t.size = g.size;
    t.mean_auto_accel =
        model_mean(g, "auto", [](const Row& x) { return x.accel_time; }, &t.models);
    if (t.models == 0) continue;
    t.accel_met = t.mean_auto_accel >= 8;
    t.mean_auto_over_skipping =
        model_mean(g, "auto", [](const Row& x) { return x.skip_accel_time; });
    t.mean_skipping_accel = model_mean(g, "skipping", [](const Row& x) { return x.accel_time; });
    auto ratio_to_auto = [&](const std::string& key) {
      double sum = 0;
      int k = 0;
      for (const std::string& m : g.models) {
        const auto& c = g.cells.at(m);
        if (!c.count(key) || !c.count("auto")) continue;
        const double a = mean(c.at("auto"), [](const Row& x) { return x.time.min_ms; });
        const double b = mean(c.at(key), [](const Row& x) { return x.time.min_ms; });
        if (a <= 0) continue;
        sum += b / a;
        ++k;
        if (key == "sampled auto" && b < a) t.exact_slower += (t.exact_slower.empty() ? "" : ", ") + m;
      }
      return k ? sum / k : 0;
    };
    t.exact_over_sampled_auto = ratio_to_auto("sampled auto");
    t.exact_over_sampled_baseline = ratio_to_auto("sampled baseline");
    for (const auto& [model, cells] : g.cells)
      for (const auto& [key, rows] : cells)
        if (key != "paper" && key.rfind("sampled", 0) != 0)
          for (const Row* x : rows)
            t.certified_wrong_pixels = std::max(t.certified_wrong_pixels, x->fidelity.wrong_pixels);
    // VTK: our auto against VTK's ray cast isosurface at the peer's size, on every model.
    int compared = 0, faster = 0;
    std::string why, sizes;
    for (const PeerRow& p : r.peers) {
      if (p.mode != "raycast" || p.ours_ms <= 0) continue;
      if (!p.available) {
        why = p.reason;
        continue;
      }
      ++compared;
      faster += p.ours_ms < p.min_ms;
      const std::string s = size_text(p.width, p.height);
      if (sizes.find(s) == std::string::npos) sizes += (sizes.empty() ? "" : ", ") + s;
    }
    if (compared == 0)
      t.vtk = r.peers.empty() ? "not run (peers off)" : "unverified (" + why + ")";
    else
      t.vtk = std::string(faster == compared ? "met" : "not met") + " (" + std::to_string(faster) +
              " of " + std::to_string(compared) + " models faster, at " + sizes + ", our " +
              r.peers.front().ours_backend + " auto)";
    out.push_back(t);
  }
  return out;
}

std::string table1_markdown(const Results& r) {
  std::ostringstream o;
  for (const Group& g : groups(r)) {
    const std::string where = "backend " + g.backend + ", " + g.size + ", views " + views_of(g);
    n_table(
        o, g,
        "**Table 1: acceleration in time** (plain baseline, every sample / this, fastest of the "
        "repetitions; " + where + ")",
        mean_cell(&Row::accel_time),
        true);
    n_table(
        o, g,
        "**Fidelity beside it: wrong pixels** (hit/miss, layer, depth over a step or colour over "
        "2/255 against the plain baseline; worst view, count and % of pixels; " + where + ")",
        [](const std::vector<const Row*>& rows, double&) {
          return fmt("%.0f", worst(rows, [](const Row& x) {
                       return double(x.fidelity.wrong_pixels);
                     })) +
                 " (" +
                 fmt("%.4f", 100 * worst(rows, [](const Row& x) { return x.fidelity.wrong_share; })) +
                 ")";
        },
        false);
    n_table(
        o, g,
        "**Acceleration in time over the skipping baseline** (the exact method to beat: skipping "
        "baseline / this; " + where + ")",
        mean_cell(&Row::skip_accel_time),
        true, false);
    n_table(
        o, g,
        "**Acceleration in voxel reads** (plain baseline / this, voxel values fetched, a sample "
        "counting 8; " + where + ")",
        mean_cell(&Row::accel_reads),
        true);
    const bool has_auto = g.cells.at(g.models.front()).count("auto") > 0;
    o << "**Per model** (" << where
      << "): baseline cost, the adaptive n, fidelity, efficiency against the limit "
         "(voxel reads / (covered pixels x 32): a cell's 8 voxels and the gradient's 24)\n\n"
         "| model | baseline ms (min / median) | baseline reads/px | auto n (or skipping "
         "baseline) | auto ms (min / median) | auto speed-up time (median) | wrong px | hit/miss "
         "px | layer px | max depth steps | PSNR dB | efficiency baseline | efficiency auto | best "
         "fixed n (speed-up) |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const std::string& m : g.models) {
      const auto& c = g.cells.at(m);
      const auto& base = c.at("baseline");
      std::string best = "";
      double best_v = 0;
      for (int n : g.ns) {
        const auto it = c.find("n=" + std::to_string(n));
        if (it == c.end()) continue;
        const double v = mean(it->second, [](const Row& x) { return x.accel_time; });
        if (v > best_v) best_v = v, best = std::to_string(n);
      }
      const double px = double(base.front()->width) * base.front()->height;
      o << "| " << m << " | " << fmt("%.1f", mean(base, [](const Row& x) { return x.time.min_ms; }))
        << " / " << fmt("%.1f", mean(base, [](const Row& x) { return x.time.median_ms; })) << " | "
        << fmt("%.1f",
               mean(base, [&](const Row& x) { return double(x.stats.voxel_reads()) / px; }))
        << " | ";
      if (has_auto) {
        const auto& a = c.at("auto");
        std::string ns;
        for (const Row* x : a) {
          if (!ns.empty()) ns += ", ";
          ns += x->chosen == "baseline" ? "baseline" : std::to_string(x->n);
        }
        o << ns << " | " << fmt("%.1f", mean(a, [](const Row& x) { return x.time.min_ms; }))
          << " / " << fmt("%.1f", mean(a, [](const Row& x) { return x.time.median_ms; })) << " | "
          << fmt("%.2f", mean(a, [](const Row& x) { return x.accel_time_median; })) << " | "
          << fmt("%.0f", worst(a, [](const Row& x) { return double(x.fidelity.wrong_pixels); }))
          << " | "
          << fmt("%.0f",
                 worst(a, [](const Row& x) { return double(x.fidelity.hit_miss_mismatch); }))
          << " | "
          << fmt("%.0f", worst(a, [](const Row& x) { return double(x.fidelity.layer_mismatch); }))
          << " | "
          << fmt("%.2f", worst(a, [](const Row& x) { return x.fidelity.max_depth_error_steps; }))
          << " | " << psnr_text(min_psnr(a)) << " | "
          << fmt("%.2f", mean(base, [](const Row& x) { return x.efficiency; })) << " | "
          << fmt("%.2f", mean(a, [](const Row& x) { return x.efficiency; })) << " | ";
      } else {
        o << "| | | | | | | | " << fmt("%.2f", mean(base, [](const Row& x) { return x.efficiency; }))
          << " |  | ";
      }
      o << best << " (" << fmt("%.2f", best_v) << ") |\n";
    }
    o << "\n";
  }
  for (const Group& g : groups(r)) exact_table(o, g);
  for (const Targets& t : targets(r))
    o << "**Targets** (" << t.backend << ", " << t.size << "): two-pass auto "
      << fmt("%.2f", t.mean_auto_accel) << "x faster than the baseline on average over " << t.models
      << " models (target 8x: " << (t.accel_met ? "met" : "not met") << "), "
      << fmt("%.2f", t.mean_auto_over_skipping)
      << "x faster than the skipping baseline (target 1.5x: "
      << (t.mean_auto_over_skipping >= 1.5 ? "met" : "not met") << "); the skipping baseline "
      << fmt("%.2f", t.mean_skipping_accel) << "x faster than the plain one; wrong pixels of "
      << "every exact configuration (all but the paper's method): at most "
      << t.certified_wrong_pixels << " (target 0: "
      << (t.certified_wrong_pixels == 0 ? "met" : "not met")
      << "); faster than VTK's isosurface ray casting on every model: " << t.vtk
      << ". Exact against sampled: exact auto " << fmt("%.2f", t.exact_over_sampled_auto)
      << "x faster than sampled auto on average (target 1.3x and never slower: "
      << (t.exact_over_sampled_auto >= 1.3 && t.exact_slower.empty() ? "met" : "not met")
      << (t.exact_slower.empty() ? "" : "; slower on " + t.exact_slower) << "), "
      << fmt("%.2f", t.exact_over_sampled_baseline)
      << "x faster than the sampled plain baseline, the paper's reference (target 6x: "
      << (t.exact_over_sampled_baseline >= 6 ? "met" : "not met") << ").\n\n";
  return o.str();
}

std::string scaling_markdown(const Results& r) {
  if (r.scaling.empty()) return "";
  std::ostringstream o;
  for (const char* axis : {"image", "volume"}) {
    std::vector<const ScalingRow*> rows;
    for (const ScalingRow& x : r.scaling)
      if (x.axis == axis) rows.push_back(&x);
    if (rows.empty()) continue;
    const ScalingRow& first = *rows.front();
    o << "**Scaling with " << (std::string(axis) == "image" ? "image size" : "volume size")
      << "** (" << first.model << ", backend " << first.backend << ", two-pass n = " << first.n
      << "; frame times without the min-max pyramid's build, which two-pass's first frame on a "
         "volume does once and which is its own column; growth is against the first row)\n\n"
      << "| image | volume | covered px | baseline ms | baseline reads | two-pass ms | "
         "min-max pyramid build ms | two-pass reads (pass 1 + pass 2) | two-pass reads / "
         "covered px | growth: covered px | voxels | baseline ms | two-pass ms | two-pass reads | "
         "hit/miss px |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    const double v0 = double(first.dims[0]) * first.dims[1] * first.dims[2];
    for (const ScalingRow* x : rows) {
      const double vox = double(x->dims[0]) * x->dims[1] * x->dims[2];
      o << "| " << size_text(x->width, x->height) << " | " << x->dims[0] << "x" << x->dims[1] << "x"
        << x->dims[2] << " | " << x->covered_pixels << " | " << fmt("%.1f", x->baseline_ms) << " | "
        << x->baseline_reads << " | " << fmt("%.1f", x->twopass_ms) << " | "
        << (x->pyramid_ms > 0 ? fmt("%.1f", x->pyramid_ms) : std::string("built before")) << " | "
        << x->twopass_reads << " (" << x->pass1_reads << " + " << x->pass2_reads << ") | "
        << fmt("%.1f", x->covered_pixels ? double(x->twopass_reads) / x->covered_pixels : 0)
        << " | "
        << fmt("%.2f", double(x->covered_pixels) / std::max<double>(1, first.covered_pixels))
        << " | " << fmt("%.2f", vox / v0) << " | "
        << fmt("%.2f", x->baseline_ms / std::max(first.baseline_ms, 1e-9)) << " | "
        << fmt("%.2f", x->twopass_ms / std::max(first.twopass_ms, 1e-9)) << " | "
        << fmt("%.2f", double(x->twopass_reads) / std::max<double>(1, first.twopass_reads)) << " | "
        << x->hit_miss << " |\n";
    }
    const ScalingRow& last = *rows.back();
    auto growth = [](double a, double b) { return fmt("%.2f", b / std::max(a, 1e-9)); };
    o << "\nFrom the first row to the last: "
      << growth(v0, double(last.dims[0]) * last.dims[1] * last.dims[2]) << "x the voxels, "
      << growth(double(first.width) * first.height, double(last.width) * last.height)
      << "x the pixels, " << growth(first.covered_pixels, last.covered_pixels)
      << "x the covered pixels; the baseline's voxel reads grew "
      << growth(first.baseline_reads, last.baseline_reads) << "x (time "
      << growth(first.baseline_ms, last.baseline_ms) << "x), two-pass's "
      << growth(first.twopass_reads, last.twopass_reads) << "x (pass 1 "
      << growth(first.pass1_reads, last.pass1_reads) << "x, pass 2 "
      << growth(first.pass2_reads, last.pass2_reads) << "x; time "
      << growth(first.twopass_ms, last.twopass_ms) << "x)";
    if (first.pyramid_ms > 0 && last.pyramid_ms > 0)
      o << "; the pyramid's build grew " << growth(first.pyramid_ms, last.pyramid_ms) << "x";
    o << ".\n\n";
  }
  return o.str();
}

std::string peers_markdown(const Results& r) {
  if (r.peers.empty()) return "";
  std::ostringstream o;
  o << "**Peers** (VTK through scripts/vtk_peer.py: its GPU ray cast in isosurface mode against "
       "our GL backend on the same GL driver, flying edges plus the mesh's draw against our CPU; "
       "ours is the default, auto, at what it settled on. ms the fastest frame; a new isovalue "
       "every frame is what interaction costs: VTK's ray cast draws it, flying edges extracts "
       "and uploads the mesh again. Against our exact image: hit/miss pixels, and where both hit "
       "the depth error along the ray in voxels (the smallest spacing), median and 95th "
       "percentile)\n\n"
       "| model | view | size | VTK mode | VTK ms (min / median) | VTK new isovalue ms "
       "(extract) | triangles | ours | our ms | our new isovalue ms | VTK / ours | "
       "VTK / ours, new isovalue | hit/miss px (%) | depth error voxels (median / p95) | note |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto ratio = [](double a, double b) { return b > 0 ? fmt("%.2f", a / b) : std::string(); };
  for (const PeerRow& p : r.peers) {
    o << "| " << p.model << " | " << p.view << " | " << size_text(p.width, p.height) << " | "
      << p.mode << " | ";
    const std::string ours = p.ours_backend + " " + p.ours_method + " | " + fmt("%.1f", p.ours_ms) +
                             " | " + fmt("%.1f", p.ours_new_iso_ms);
    if (p.available) {
      o << fmt("%.1f", p.min_ms) << " / " << fmt("%.1f", p.median_ms) << " | "
        << fmt("%.1f", p.new_iso_ms)
        << (p.mode == "contour" ? " (" + fmt("%.1f", p.extract_ms) + ")" : "") << " | "
        << (p.mode == "contour" ? std::to_string(p.triangles) : "") << " | " << ours << " | "
        << ratio(p.min_ms, p.ours_ms) << " | " << ratio(p.new_iso_ms, p.ours_new_iso_ms) << " | ";
      if (p.mismatch_share < 0)
        o << "size differs | | ";
      else
        o << p.hit_miss << " (" << fmt("%.3f", 100 * p.mismatch_share) << ") | "
          << (p.depth_median_vox < 0
                  ? std::string("no depth")
                  : fmt("%.2f", p.depth_median_vox) + " / " + fmt("%.2f", p.depth_p95_vox))
          << " | ";
      o << p.vtk_version << ", " << p.renderer << " |\n";
    } else if (p.unavailable) {
      o << " | | | | | | | | | | skipped: " << p.reason << " |\n";
    } else {
      o << " | | | " << ours << " | | | | | failed: " << p.reason << " |\n";
    }
  }
  o << "\n";
  return o.str();
}

}  // namespace isocast::bench
