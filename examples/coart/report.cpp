// coart report: one self-contained HTML file with SVG plots of a model and its held-out scores.
#include "commands.hpp"

#include <CLI/CLI.hpp>
#include "player.hpp"

#include <coart/io/read.hpp>
#include <coart/io/write.hpp>
#include <coart/version.hpp>

#include <coart/core/text.hpp>
#include <coart/io/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>

namespace coart::tool {

std::string terminal_text(std::string_view s) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string o;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 32 && c != '\n' && c != '\t') || u == 127) {
      o += "\\x";
      o += hex[u >> 4];
      o += hex[u & 15];
    } else {
      o += c;
    }
  }
  return o;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

namespace {
const char* const palette[] = {"#111111", "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"};

std::string num(double v, int digits = 4) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

struct Series {
  std::string name;
  std::vector<double> x, y;
  bool dashed = false;
};

/// Round tick positions covering [lo, hi]: steps of 1, 2 or 5 times a power of ten, about
/// `target` of them; the range widens to the outer ticks.
std::vector<double> round_ticks(double& lo, double& hi, int target = 5) {
  if (!(hi > lo)) hi = lo + 1;
  const double raw = (hi - lo) / target, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 5.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  lo = std::floor(lo / step + 1e-9) * step;
  hi = std::ceil(hi / step - 1e-9) * step;
  std::vector<double> t;
  for (double v = lo; v <= hi + step * 1e-6; v += step)
    t.push_back(std::abs(v) < step * 1e-9 ? 0 : v);
  return t;
}

/// A line plot as inline SVG: labelled axes with round ticks, a legend, one polyline per series.
std::string svg_plot(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                     const std::vector<Series>& series, double w = 560, double h = 300) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  const std::vector<double> xt = round_ticks(x0, x1, 8), yt = round_ticks(y0, y1, 5);
  const double l = 64, r = 12, t = 28, b = 40, pw = w - l - r, ph = h - t - b;
  auto X = [&](double x) { return l + (x - x0) / (x1 - x0) * pw; };
  auto Y = [&](double y) { return t + (1 - (y - y0) / (y1 - y0)) * ph; };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h
    << "' font-family='sans-serif' font-size='11'>";
  o << "<text x='" << l << "' y='16' font-size='13' font-weight='bold'>" << html_escape(title)
    << "</text>";
  o << "<rect x='" << l << "' y='" << t << "' width='" << pw << "' height='" << ph
    << "' fill='none' stroke='#999'/>";
  for (double xv : xt)
    o << "<text x='" << X(xv) << "' y='" << (t + ph + 14) << "' text-anchor='middle'>" << num(xv, 3)
      << "</text>";
  for (double yv : yt)
    o << "<text x='" << (l - 4) << "' y='" << (Y(yv) + 4) << "' text-anchor='end'>" << num(yv, 3)
      << "</text><line x1='" << l << "' x2='" << (l + pw) << "' y1='" << Y(yv) << "' y2='" << Y(yv)
      << "' stroke='#eee'/>";
  o << "<text x='" << (l + pw / 2) << "' y='" << (h - 6) << "' text-anchor='middle'>"
    << html_escape(xlabel) << "</text><text transform='translate(12," << (t + ph / 2)
    << ") rotate(-90)' text-anchor='middle'>" << html_escape(ylabel) << "</text>";
  for (std::size_t s = 0; s < series.size(); ++s) {
    const char* colour = palette[s % 6];
    o << "<polyline fill='none' stroke='" << colour << "' stroke-width='1.6'"
      << (series[s].dashed ? " stroke-dasharray='5,3'" : "") << " points='";
    for (std::size_t i = 0; i < series[s].x.size(); ++i)
      o << num(X(series[s].x[i]), 6) << ',' << num(Y(series[s].y[i]), 6) << ' ';
    o << "'/>";
    const double lx = l + 8 + 150 * static_cast<double>(s % 4),
                 ly = t + 12 + 14 * static_cast<double>(s / 4);
    o << "<line x1='" << lx << "' x2='" << (lx + 16) << "' y1='" << (ly - 4) << "' y2='" << (ly - 4)
      << "' stroke='" << colour << "' stroke-width='2'/><text x='" << (lx + 20) << "' y='" << ly
      << "'>" << html_escape(series[s].name) << "</text>";
  }
  o << "</svg>";
  return o.str();
}

/// One metric per method as horizontal bars with their 95% interval as whiskers, and an optional
/// reference line (the capture's own value, e.g. a range ratio of 1).
struct Bar {
  std::string name;
  double value = 0, lo = NAN, hi = NAN;
};
std::string svg_bars(const std::string& title, const std::string& xlabel,
                     const std::vector<Bar>& bars, double reference = NAN) {
  double x0 = 0, x1 = std::isfinite(reference) ? reference : 0;
  for (const auto& b : bars) {
    for (double v : {b.value, b.hi, b.lo})
      if (std::isfinite(v)) x0 = std::min(x0, v), x1 = std::max(x1, v);
  }
  const std::vector<double> xt = round_ticks(x0, x1, 5);
  const double w = 380, l = 150, r = 16, t = 28, row = 18, b = 36;
  const double pw = w - l - r, ph = row * static_cast<double>(bars.size()), h = t + ph + b;
  auto X = [&](double x) { return l + (x - x0) / (x1 - x0) * pw; };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h
    << "' font-family='sans-serif' font-size='11'>";
  o << "<text x='8' y='16' font-size='13' font-weight='bold'>" << html_escape(title) << "</text>";
  for (double xv : xt)
    o << "<line x1='" << X(xv) << "' x2='" << X(xv) << "' y1='" << t << "' y2='" << (t + ph)
      << "' stroke='#eee'/><text x='" << X(xv) << "' y='" << (t + ph + 14)
      << "' text-anchor='middle'>" << num(xv, 3) << "</text>";
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const auto& bar = bars[i];
    const double y = t + row * static_cast<double>(i);
    o << "<text x='" << (l - 6) << "' y='" << (y + 13) << "' text-anchor='end'>"
      << html_escape(bar.name) << "</text>";
    if (!std::isfinite(bar.value)) continue;
    const double a = X(std::min(0.0, bar.value)), z = X(std::max(0.0, bar.value));
    o << "<rect x='" << a << "' y='" << (y + 3) << "' width='" << std::max(z - a, 0.5)
      << "' height='" << (row - 6) << "' fill='" << palette[i % 6] << "'/>";
    if (std::isfinite(bar.lo) && std::isfinite(bar.hi))
      o << "<line x1='" << X(bar.lo) << "' x2='" << X(bar.hi) << "' y1='" << (y + row / 2)
        << "' y2='" << (y + row / 2) << "' stroke='#000'/><line x1='" << X(bar.lo) << "' x2='"
        << X(bar.lo) << "' y1='" << (y + 5) << "' y2='" << (y + row - 5)
        << "' stroke='#000'/><line x1='" << X(bar.hi) << "' x2='" << X(bar.hi) << "' y1='"
        << (y + 5) << "' y2='" << (y + row - 5) << "' stroke='#000'/>";
  }
  if (std::isfinite(reference))
    o << "<line x1='" << X(reference) << "' x2='" << X(reference) << "' y1='" << t << "' y2='"
      << (t + ph) << "' stroke='#000' stroke-dasharray='4,3'/>";
  o << "<rect x='" << l << "' y='" << t << "' width='" << pw << "' height='" << ph
    << "' fill='none' stroke='#999'/><text x='" << (l + pw / 2) << "' y='" << (h - 6)
    << "' text-anchor='middle'>" << html_escape(xlabel) << "</text></svg>";
  return o.str();
}
}  // namespace

std::string report_html(const nlohmann::json& ev, const nlohmann::json* sweep,
                        const std::string& model_path, const std::string& motion_path,
                        const std::string& player = "") {
  const auto& rep = ev["report"];
  std::ostringstream h;
  h << "<!doctype html><html><head><meta charset='utf-8'><title>coart report</title><style>"
       "body{font-family:sans-serif;margin:24px;max-width:1200px}"
       "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px "
       "10px;text-align:right}"
       "th:first-child,td:first-child{text-align:left}.plots{display:flex;flex-wrap:wrap;gap:12px}"
       "</style></head><body>";
  h << "<h1>coart report</h1><p>Model <code>" << html_escape(model_path)
    << "</code>, held-out motion <code>" << html_escape(motion_path)
    << "</code>: " << ev["frames"].get<std::size_t>() << " frames, "
    << ev["phones"].get<std::size_t>() << " phones, " << html_escape(ev["keys"].get<std::string>())
    << " key shapes. coart " << version_string << ".</p>";
  h << "<h2>Held-out scores</h2><table><tr><th>method</th><th>keys</th><th>RMSE [95%]</th>"
       "<th>correlation [95%]</th><th>bilabial aperture error</th><th>range ratio</th>"
       "<th>closures hit</th><th>jerk ratio</th></tr>";
  auto ci = [&](const nlohmann::json& m, const char* k, int digits) {
    if (!m.contains("intervals") || m["intervals"][k].is_null()) return std::string();
    return " [" + num(m["intervals"][k]["lo"].get<double>(), digits) + ", " +
           num(m["intervals"][k]["hi"].get<double>(), digits) + "]";
  };
  auto opt = [&](const nlohmann::json& x, int digits) {
    return x.is_number() ? num(x.get<double>(), digits) : std::string("-");
  };
  for (const auto& [m, s] : ev["methods"].items()) {
    h << "<tr><td>" << html_escape(m) << "</td><td>" << html_escape(s["keys"].get<std::string>())
      << "</td><td>" << num(s["rmse"].get<double>()) << ci(s, "rmse", 4) << "</td><td>"
      << num(s["corr"].get<double>(), 3) << ci(s, "corr", 3) << "</td><td>"
      << num(s["bilabial"].get<double>()) << "</td><td>" << opt(s["range_ratio"], 2) << "</td><td>"
      << opt(s["closure_hit_rate"], 2) << "</td><td>" << opt(s["jerk_ratio"], 2) << "</td></tr>";
  }
  h << "</table><div class='plots'>";
  struct Plot {
    const char* key;
    const char* title;
    const char* axis;
    double reference;
  };
  for (const Plot& p :
       {Plot{"rmse", "RMSE", "RMSE (channel units; lower is better)", NAN},
        Plot{"corr", "Correlation", "mean correlation per channel", 1.0},
        Plot{"range_ratio", "Range ratio", "std of prediction / std of capture", 1.0},
        Plot{"closure_hit_rate", "Closures at P/B/M", "share of bilabials closed", 1.0},
        Plot{"jerk_ratio", "Smoothness", "mean squared jerk / the capture's", 1.0}}) {
    std::vector<Bar> bars;
    for (const auto& [m, s] : ev["methods"].items()) {
      Bar bar{m, s[p.key].is_number() ? s[p.key].get<double>() : NAN};
      if (s.contains("intervals") && s["intervals"].contains(p.key) &&
          s["intervals"][p.key].is_object())
        bar.lo = s["intervals"][p.key]["lo"].get<double>(),
        bar.hi = s["intervals"][p.key]["hi"].get<double>();
      bars.push_back(bar);
    }
    h << svg_bars(p.title, p.axis, bars, p.reference);
  }
  h << "</div>";
  const auto& c = ev["coverage"];
  h << "<p>Segments: " << num(100 * c["exact"].get<double>(), 3) << "% exact n-grams, "
    << num(100 * c["class"].get<double>(), 3) << "% viseme-class, "
    << num(100 * c["pooled"].get<double>(), 3) << "% pooled, "
    << num(100 * c["linear"].get<double>(), 3) << "% linear.</p>";
  h << "<h2>Learned co-articulation curves (as the paper's Figures 4 and 5)</h2><div "
       "class='plots'>";
  for (const auto& g : rep["ngrams"]) {
    std::vector<Series> ss;
    std::string name;
    for (const auto& p : g["phones"]) name += (name.empty() ? "" : "-") + p.get<std::string>();
    std::size_t k = 0;
    for (const auto& curve : g["curves"]) {
      Series s;
      s.name = "F" + std::to_string(k) + " (" + g["phones"][k].get<std::string>() + ")";
      for (std::size_t i = 0; i < curve.size(); ++i)
        s.x.push_back(static_cast<double>(i) / static_cast<double>(curve.size() - 1)),
            s.y.push_back(curve[i].get<double>());
      ss.push_back(std::move(s));
      ++k;
    }
    h << svg_plot(name + " (" + std::to_string(g["count"].get<int>()) + " in training)",
                  "position in the n-gram (0 = first phone's sample, 1 = last's)", "weight", ss,
                  380, 260);
  }
  h << "</div>";
  if (sweep) {
    Series s;
    s.name = "C(D)";
    for (const auto& row : (*sweep)["sweep"])
      s.x.push_back(row["degree"].get<double>()), s.y.push_back(row["C"].get<double>());
    h << "<h2>Total fitting error by polynomial degree (as the paper's Figure 6)</h2>"
      << svg_plot("C(D)", "polynomial degree D", "total fitting error C(D)", {s});
  }
  if (!player.empty())
    h << "<h2>The held-out phones, synthesized</h2><p>The model's animation of the held-out "
         "phones on the rig, played in the browser (the phone row: the alignment).</p>"
      << player;
  h << "<h2>Held-out trajectories</h2><div class='plots'>";
  const auto& times = rep["times"];
  for (const auto& [name, tr] : rep["trajectories"].items()) {
    std::vector<Series> ss;
    for (const char* m :
         {"truth", "dominance_articulated", "dominance", "learned", "linear", "cohen_massaro"}) {
      if (!tr.contains(m)) continue;
      Series s;
      s.name = m;
      s.dashed = std::string(m) != "truth" && std::string(m) != "dominance_articulated";
      for (std::size_t i = 0; i < times.size(); ++i)
        s.x.push_back(times[i].get<double>()), s.y.push_back(tr[m][i].get<double>());
      ss.push_back(std::move(s));
    }
    h << svg_plot(name, "time (s)", name + " (channel units)", ss, 1150, 280);
  }
  h << "</div></body></html>\n";
  return h.str();
}

Action add_report(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "report",
      "One self-contained HTML page: learned curves, C(D), held-out trajectories, scores");
  auto model = std::make_shared<std::string>();
  auto motion = std::make_shared<std::string>();
  auto align = std::make_shared<std::string>();
  auto range = std::make_shared<std::string>();
  auto sweep = std::make_shared<std::string>();
  auto channels = std::make_shared<std::string>("jawOpen,mouthClose,mouthFunnel");
  auto out = std::make_shared<std::string>();
  auto player = std::make_shared<bool>(false);
  auto output = std::make_shared<OutputOptions>();
  auto wav = std::make_shared<std::string>();
  cmd->add_option("--model", *model, "Model file (.coart)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--motion", *motion, "Held-out motion")->required()->check(CLI::ExistingFile);
  cmd->add_option("--align", *align, "Its alignment")->required()->check(CLI::ExistingFile);
  cmd->add_option("--range", *range, "START:END seconds to score");
  cmd->add_option("--sweep", *sweep, "C(D) from `coart sweep --json` to plot")
      ->check(CLI::ExistingFile);
  auto* channels_given = cmd->add_option("--channels", *channels,
                                         "Channels whose trajectories to plot (comma-separated)")
                             ->capture_default_str();
  cmd->add_option("-o,--output", *out, "The .html to write")->required();
  cmd->add_flag("--player", *player,
                "Add a player: the held-out phones synthesized with the model on the rig, "
                "played in the page (three.js, inline)");
  cmd->add_option("--rig", output->rig,
                  "Rig .glb for --player (default: the bundled ICT FaceKit head)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--target-map", output->target_map, "Its target map, as for synth")
      ->check(CLI::ExistingFile);
  cmd->add_option("--wav", *wav, "The held-out take's speech, for --player")
      ->check(CLI::ExistingFile);
  return [=]() {
    if (!cmd->parsed()) return -1;
    if (std::filesystem::path(*out).extension() != ".html")
      throw OptionError("-o " + *out + ": the report is written as .html");
    if (!*player && (!output->rig.empty() || !wav->empty() || !output->target_map.empty()))
      throw OptionError("--rig, --target-map and --wav go with --player");
    check_outputs_distinct({*model, *motion, *align, *sweep, output->rig, *wav}, {*out});
    // the player first: its inputs and its script are checked before the evaluation
    std::string script;
    PlayerMedia media;
    if (*player) {
      script = player_script();
      media = read_player_media("", *wav, "");  // the rig is read when it is animated
    }
    nlohmann::json sw;  // read first: a bad sweep file fails before the evaluation
    if (!sweep->empty()) {
      sw = parse_json(read_file(*sweep), *sweep);
      const auto rows = JsonAt(sw, *sweep)["sweep"];  // what report_html reads
      for (std::size_t i = 0; i < rows.size(); ++i) {
        rows[i]["degree"].number();
        rows[i]["C"].number();
      }
    }
    EvalJob job;
    job.load_model(*model);
    job.motion = read_motion_file(*motion);
    job.phones = read_alignment(*align);
    if (!range->empty()) std::tie(job.range_start, job.range_end) = parse_range(*range);
    job.report = true;
    for (auto c : split(*channels, ",", false)) {
      job.report_channels.emplace_back(trim(c));
      const auto& have = job.motion.channels;
      if (channels_given->count() > 0 &&
          std::find(have.begin(), have.end(), job.report_channels.back()) == have.end())
        throw OptionError("--channels: '" + job.report_channels.back() + "' is not a channel of " +
                          *motion);
    }
    const nlohmann::json ev = run_eval(job);
    std::string section;
    if (*player) {
      SynthJob s;
      s.model_bytes = job.model_bytes;
      s.model_path = job.model_path;
      s.degree = job.degree;
      s.max_order = job.max_order;
      s.phones = job.phones;
      s.phones.phones.clear();
      for (const auto& p : job.phones.phones)  // the phones of the scored range
        if (p.end > job.range_start && p.start < job.range_end) s.phones.phones.push_back(p);
      if (s.phones.empty()) throw OptionError("--player: no phones in the range scored");
      media.glb = animation_glb(run_synth(s), *output);
      media.glb_path = output->rig.empty() ? "ict-mouth.glb" : output->rig;
      media.phones = s.phones;
      section = player_section(media, script);
    }
    write_file_atomically(
        *out, report_html(ev, sweep->empty() ? nullptr : &sw, *model, *motion, section));
    std::printf("wrote %s\n", out->c_str());
    return 0;
  };
}

}  // namespace coart::tool
