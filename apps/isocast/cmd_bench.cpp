// `isocast bench`: the benchmark suite, driven by a manifest of models
// (bench/manifests/quick.json, full.json): baseline against two-pass for n = 1..10 and auto per
// model, backend and image size, with fidelity and efficiency, an image sheet per model, the
// scaling study and the VTK peers; writes CSV, JSON, Markdown, plots and a results page.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "bench/manifest.h"
#include "bench/runner.h"
#include "bench/writers.h"
#include "commands.h"
#include "option_checks.h"
#include "volume_source.h"

namespace isocast::cli {
namespace {

namespace fs = std::filesystem;

struct BenchCliOptions {
  std::string manifest = "bench/manifests/quick.json", out, backend, page, only;
  std::string peer_script = "scripts/vtk_peer.py", python = "/usr/bin/python3";
  std::string plot_script = "scripts/plot_bench.py";
  bool peers = false, no_peers = false, no_plots = false, no_scaling = false, dry_run = false;
  int threads = -1;
  std::string command;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string quote_arg(const std::string& s) {
  if (s.find_first_of(" '\"$\\") == std::string::npos) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The plots (scripts/plot_bench.py, matplotlib under Debian's python): the PNGs it made.
std::vector<std::string> make_plots(const BenchCliOptions& o, const std::string& out) {
  if (!fs::exists(o.plot_script)) {
    std::fprintf(stderr, "bench: plots skipped: %s not found\n", o.plot_script.c_str());
    return {};
  }
  const std::string dir = out + "/plots";
  fs::create_directories(dir);
  const std::string cmd = quote_arg(o.python) + " " + quote_arg(o.plot_script) + " " +
                          quote_arg(out + "/results.csv") + " " + quote_arg(out + "/scaling.csv") +
                          " " + quote_arg(dir) + " > " + quote_arg(dir + "/plot.log") + " 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "bench: plots failed (is python3-matplotlib installed for %s?), see %s\n",
                 o.python.c_str(), (dir + "/plot.log").c_str());
    return {};
  }
  std::vector<std::string> pngs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") pngs.push_back(e.path().string());
  std::sort(pngs.begin(), pngs.end());
  return pngs;
}

// Copies the figures next to the page (images/results/) and returns their paths from the page.
std::vector<std::string> publish(const std::vector<std::string>& files, const fs::path& page,
                                 const std::string& prefix) {
  const fs::path dir = page.parent_path() / "images" / "results";
  fs::create_directories(dir);
  std::vector<std::string> out;
  for (const std::string& f : files) {
    const std::string name = prefix + fs::path(f).filename().string();
    fs::copy_file(f, dir / name, fs::copy_options::overwrite_existing);
    out.push_back("images/results/" + name);
  }
  return out;
}

int run(const BenchCliOptions& o) {
  const bench::Manifest m = bench::load_manifest(o.manifest);
  bench::RunOptions ro;
  ro.out_dir = o.out.empty() ? "out/bench/" + bench::slug(m.name) : o.out;
  ro.only = split(o.only);
  if (!o.backend.empty()) ro.backend = o.backend;
  if (o.peers) ro.peers = true;
  if (o.no_peers) ro.peers = false;
  if (o.threads >= 0) ro.threads = o.threads;
  ro.scaling = !o.no_scaling;
  ro.peer_script = o.peer_script;
  ro.python = o.python;
  ro.command = o.command;
  if (o.dry_run) {
    const bench::Plan p = bench::plan_suite(m, ro);
    std::printf("%s: %d steps, %d renders in the configurations\n", m.path.c_str(), p.steps,
                p.renders);
    for (const std::string& l : p.lines) std::printf("  %s\n", l.c_str());
    return 0;
  }
  const bench::Results r = bench::run_suite(m, ro);
  const std::string& out = ro.out_dir;
  write_text(out + "/results.csv", bench::rows_csv(r));
  write_text(out + "/scaling.csv", bench::scaling_csv(r));
  write_text(out + "/peers.csv", bench::peers_csv(r));
  write_text(out + "/results.json", bench::results_json(r));
  const std::string tables =
      bench::table1_markdown(r) + bench::scaling_markdown(r) + bench::peers_markdown(r);
  write_text(out + "/table1.md", tables);
  const std::vector<std::string> plots =
      o.no_plots ? std::vector<std::string>{} : make_plots(o, out);
  if (!o.page.empty()) {
    bench::PageFigures figures;
    figures.prefix = bench::slug(m.name) + "_";
    figures.plots = publish(plots, o.page, figures.prefix);
    figures.sheets = publish(r.sheets, o.page, figures.prefix + "sheet_");
    write_text(o.page, bench::results_page(r, figures));
  }
  std::printf("%s", tables.c_str());
  std::printf("wrote %s/{results.csv,results.json,scaling.csv,peers.csv,table1.md}%s%s%s\n",
              out.c_str(), plots.empty() ? "" : ", plots/", r.sheets.empty() ? "" : ", sheets/",
              o.page.empty() ? "" : (" and " + o.page).c_str());
  return 0;
}

}  // namespace

Action add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchCliOptions>();
  CLI::App* c = app.add_subcommand(
      "bench", "Run the benchmark suite of a manifest: baseline against two-pass per model");
  c->add_option("--manifest", o->manifest, "Manifest JSON (bench/manifests/quick.json, full.json)")
      ->capture_default_str();
  c->add_option("--out", o->out, "Output folder (default out/bench/<manifest name>)");
  c->add_option("--backend", o->backend, "Run on this backend instead of the manifest's")
      ->check(CLI::IsMember({"cpu", "gl", "auto"}));
  integer_in(
      c->add_option("--threads", o->threads, "CPU threads (0: all; default: the manifest's)"), 0,
      1024);
  c->add_option("--only", o->only, "Only these models, comma separated");
  c->add_flag("--peers", o->peers, "Run the VTK peers (scripts/vtk_peer.py)");
  c->add_flag("--no-peers", o->no_peers, "Skip the VTK peers")->excludes("--peers");
  c->add_option("--vtk-peer", o->peer_script, "The VTK peer script")->capture_default_str();
  c->add_option("--python", o->python, "Python for the peer and plot scripts")
      ->capture_default_str();
  c->add_option("--plot-script", o->plot_script, "The plot script (matplotlib)")
      ->capture_default_str();
  c->add_flag("--no-plots", o->no_plots, "Skip the plots");
  c->add_flag("--no-scaling", o->no_scaling, "Skip the scaling study");
  c->add_option("--page", o->page,
                "Also write the results page here (e.g. docs/results.md), its figures in "
                "images/results/ beside it");
  c->add_flag("--dry-run", o->dry_run, "Check the manifest and print the plan; render nothing");
  c->callback([c, o] {
    o->command = "isocast bench";
    for (const CLI::Option* opt : c->get_options()) {
      if (opt->count() == 0 || opt->get_name() == "--help") continue;
      o->command += " " + opt->get_name();
      if (opt->get_type_size() != 0)
        for (const std::string& v : opt->results()) o->command += " " + quote_arg(v);
    }
  });
  return [o] { return run(*o); };
}

}  // namespace isocast::cli
