// coart report: one self-contained HTML file with SVG plots of a model and its held-out scores.
#include "tool.hpp"

#include <CLI/CLI.hpp>
#include "shared/player.hpp"

#include <coart/eval/method_label.hpp>
#include <coart/io/method_order.hpp>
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

namespace {
/// Colours of the n-gram plots' phones (not methods: each method has its own, method_colour()).
const char* const palette[] = {"#111111", "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"};

std::string num(double v, int digits = 4) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

/// The width of `s` in 11 px sans-serif, over-estimated (0.62 em a character: wider than the
/// average of DejaVu Sans and Liberation Sans), so that what is laid out with it fits.
double text_width(const std::string& s, double px = 11) {
  double n = 0;
  for (unsigned char c : s) n += (c & 0xc0) != 0x80;  // UTF-8: count characters, not bytes
  return 0.62 * px * n;
}

struct Series {
  std::string name;
  std::vector<double> x, y;
  bool dashed = false;
  std::string colour = {};  ///< "" = the palette's, by position
  std::string method = {};  ///< the method's id (data-method, for scripts and tests)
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

/// A line plot as inline SVG: labelled axes with round ticks, one polyline per series, and a
/// legend between the title and the plot, its entries in rows as wide as the plot (a row more
/// when they do not fit: never clipped, never over the lines).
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
  const double l = 64, r = 12, b = 40, pw = w - l - r;
  // the legend's entries, laid out in rows (a swatch of 16 px, 4 px, the name, 16 px apart)
  struct Entry {
    double x, row;
  };
  std::vector<Entry> at;
  double lx = l, rows = series.empty() ? 0 : 1;
  for (const auto& s : series) {
    const double ew = 20 + text_width(s.name);
    if (lx > l && lx + ew > l + pw) lx = l, ++rows;
    at.push_back({lx, rows - 1});
    lx += ew + 16;
  }
  const double t = 28 + 15 * rows, ph = h - 28 - b;  // the plot keeps its height
  h = t + ph + b;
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
    const std::string colour = series[s].colour.empty() ? palette[s % 6] : series[s].colour;
    const std::string method =
        series[s].method.empty() ? "" : " data-method='" + html_escape(series[s].method) + "'";
    o << "<polyline fill='none' stroke='" << colour << "' stroke-width='1.6'"
      << (series[s].dashed ? " stroke-dasharray='5,3'" : "") << method << " points='";
    for (std::size_t i = 0; i < series[s].x.size(); ++i)
      o << num(X(series[s].x[i]), 6) << ',' << num(Y(series[s].y[i]), 6) << ' ';
    o << "'/>";
    const double ex = at[s].x, ey = 36 + 15 * at[s].row;
    o << "<g class='legend'" << method << "><line x1='" << ex << "' x2='" << (ex + 16) << "' y1='"
      << (ey - 4) << "' y2='" << (ey - 4) << "' stroke='" << colour << "' stroke-width='2'"
      << (series[s].dashed ? " stroke-dasharray='5,3'" : "") << "/><text x='" << (ex + 20)
      << "' y='" << ey << "'>" << html_escape(series[s].name) << "</text></g>";
  }
  o << "</svg>";
  return o.str();
}

/// One metric per method as horizontal bars with their 95% interval as whiskers, and an optional
/// reference line (the capture's own value, e.g. a range ratio of 1). The names' column is as
/// wide as the longest name.
struct Bar {
  std::string name;
  double value = 0, lo = NAN, hi = NAN;
  std::string colour = {}, method = {};
};
std::string svg_bars(const std::string& title, const std::string& xlabel,
                     const std::vector<Bar>& bars, double reference = NAN) {
  double x0 = 0, x1 = std::isfinite(reference) ? reference : 0;
  for (const auto& b : bars) {
    for (double v : {b.value, b.hi, b.lo})
      if (std::isfinite(v)) x0 = std::min(x0, v), x1 = std::max(x1, v);
  }
  const std::vector<double> xt = round_ticks(x0, x1, 5);
  double l = 60;
  for (const auto& bar : bars) l = std::max(l, 14 + text_width(bar.name));
  const double pw = 220, r = 16, t = 28, row = 18, b = 36;
  const double w = std::max(l + pw + r, 16 + text_width(title, 13)),
               ph = row * static_cast<double>(bars.size()), h = t + ph + b;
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
      << "' height='" << (row - 6) << "' fill='"
      << (bar.colour.empty() ? palette[i % 6] : bar.colour.c_str()) << "'"
      << (bar.method.empty() ? "" : " data-method='" + html_escape(bar.method) + "'") << "/>";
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

/// "39.9" for 39.9, "12" for 12: seconds as people write them.
std::string seconds(double v) { return num(v, 4); }

/// What the sections of the report read: the evaluation (coart eval --json with "report"), its
/// methods each shown once (one identical to another is shown with it), the range scored, and
/// the methods marked as used by synthesis and best.
struct ReportData {
  explicit ReportData(const nlohmann::json& e)
      : ev(e), methods(e["methods"]), times(e["report"]["times"]) {
    for (const auto& id : method_order(methods))
      if (!methods[id].contains("same_as")) shown.push_back(id);
    t0 = times.empty() ? 0 : times.front().get<double>();
    t1 = times.empty() ? 0 : times.back().get<double>();
    synthesis = ev.value("synthesis", "");
    best = ev.value("best", "");
  }
  const nlohmann::json& ev;
  const nlohmann::json& methods;
  const nlohmann::json& times;
  std::vector<std::string> shown;
  double t0 = 0, t1 = 0;
  std::string synthesis, best;
};

/// The marks after a method's name: used by synthesis, best RMSE.
void method_marks(std::ostream& h, const ReportData& r, const std::string& id) {
  if (id == r.synthesis) h << "<span class='mark synthesis'>used by synthesis</span>";
  if (id == r.best) h << "<span class='mark best'>best RMSE</span>";
}

/// The page's head (its style) and the opening paragraph: what is scored, on what.
void page_head(std::ostream& h, const ReportData& r, const std::string& model_path,
               const std::string& motion_path) {
  h << "<!doctype html><html><head><meta charset='utf-8'><title>coart report</title><style>"
       "body{font-family:sans-serif;margin:24px;max-width:1200px;line-height:1.4}"
       "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px "
       "10px;text-align:right}"
       "td{white-space:nowrap}th:first-child,td:first-child{text-align:left;white-space:normal}"
       ".plots{display:flex;flex-wrap:wrap;gap:12px}"
       ".swatch{display:inline-block;width:10px;height:10px;margin-right:6px}"
       ".mark{font-size:11px;padding:1px 5px;margin-left:6px;border-radius:3px;white-space:nowrap}"
       ".synthesis{background:#fde2e2}.best{background:#e2f0d9}"
       "dt{font-weight:bold;margin-top:6px}dd{margin-left:20px}.note{color:#444}"
       "</style></head><body>";
  h << "<h1>coart report</h1><p>How well the model <code>" << html_escape(model_path)
    << "</code> predicts motion it did not learn from: the capture <code>"
    << html_escape(motion_path) << "</code> from " << seconds(r.t0) << " to " << seconds(r.t1)
    << " s (" << r.ev["frames"].get<std::size_t>() << " frames, "
    << r.ev["phones"].get<std::size_t>()
    << " phones: the frames from the first held-out phone's sample to the last), beside the "
       "baselines. Every method blends key shapes (one face pose per "
       "phone) over time; they differ in how. coart "
    << version_string << ".</p>";
}

/// The table of held-out scores, a row per method shown.
void scores_table(std::ostream& h, const ReportData& r) {
  h << "<h2>Held-out scores</h2><table><tr><th>method</th>"
       "<th title='the key shapes the method blends'>key shapes</th>"
       "<th title='root-mean-square error against the capture'>RMSE [95% interval]</th>"
       "<th title='correlation with the capture, per channel, averaged'>correlation [95%]</th>"
       "<th title='lip aperture error at P, B and M'>bilabial aperture error</th>"
       "<th title=\"the prediction's standard deviation over the capture's\">range ratio</th>"
       "<th title='the share of P, B and M whose lips close'>closures hit</th>"
       "<th title=\"mean squared jerk over the capture's\">jerk ratio</th></tr>";
  auto ci = [&](const nlohmann::json& m, const char* k, int digits) {
    if (!m.contains("intervals") || m["intervals"][k].is_null()) return std::string();
    return " [" + num(m["intervals"][k]["lo"].get<double>(), digits) + ", " +
           num(m["intervals"][k]["hi"].get<double>(), digits) + "]";
  };
  auto opt = [&](const nlohmann::json& x, int digits) {
    return x.is_number() ? num(x.get<double>(), digits) : std::string("-");
  };
  for (const auto& id : r.shown) {
    const auto& s = r.methods[id];
    h << "<tr data-method='" << html_escape(id)
      << "'><td><span class='swatch' style='background:" << method_colour(id) << "'></span>"
      << html_escape(shown_label(r.methods, id));
    method_marks(h, r, id);
    h << "</td><td>" << html_escape(s["keys"].get<std::string>()) << "</td><td>"
      << num(s["rmse"].get<double>()) << ci(s, "rmse", 4) << "</td><td>"
      << num(s["corr"].get<double>(), 3) << ci(s, "corr", 3) << "</td><td>"
      << num(s["bilabial"].get<double>()) << "</td><td>" << opt(s["range_ratio"], 2) << "</td><td>"
      << opt(s["closure_hit_rate"], 2) << "</td><td>" << opt(s["jerk_ratio"], 2) << "</td></tr>";
  }
  h << "</table>";
}

/// Under the table: the notes on the methods, what each score means, and what each method does.
void score_notes(std::ostream& h, const ReportData& r) {
  const std::string keys = r.ev["keys"].get<std::string>();
  for (const auto& n : method_notes(r.ev))
    h << "<p class='note'>Note: " << html_escape(n) << "</p>";
  h << "<p class='note'><b>RMSE</b>: root-mean-square error between the prediction and the "
       "capture, over every channel and frame, in the channels' units (lower is better). "
       "<b>Correlation</b>: of the prediction with the capture, per channel, averaged (1 is "
       "best). <b>Bilabial aperture error</b>: how far the lips are from the capture's at P, B "
       "and M. <b>Range ratio</b>: the prediction's standard deviation over the capture's (1: as "
       "much motion as the capture; below: damped). <b>Closures hit</b>: the share of P, B and M "
       "at which the lips close. <b>Jerk ratio</b>: the mean squared jerk (the third derivative "
       "of the motion) over the capture's (above 1: jittery). <b>[95% interval]</b>: the paired "
       "block bootstrap's 95% confidence interval. <b>Key shapes</b>: "
    << (keys == "solved"   ? "solved: each method's key shapes are solved for its own blending on "
                             "the training data."
        : keys == "data"   ? "data: every method blends the phones' mean poses of the training "
                             "data."
        : keys == "oracle" ? "oracle: every method blends each held-out phone's own pose."
                           : html_escape(keys) + ".")
    << "</p><h3>The methods</h3><dl>";
  for (const auto& id : method_order(r.methods)) {
    h << "<dt><span class='swatch' style='background:"
      << method_colour(r.methods[id].value("same_as", id)) << "'></span>"
      << html_escape(method_label(id)) << "</dt><dd>" << html_escape(method_description(id));
    h << ".";
    method_marks(h, r, id);
    h << "</dd>";
  }
  h << "</dl>";
}

/// A bar plot of each score, the methods' bars with their intervals, and what they show.
void score_bars(std::ostream& h, const ReportData& r) {
  h << "<div class='plots'>";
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
    for (const auto& id : r.shown) {
      const auto& s = r.methods[id];
      Bar bar{method_label(id), s[p.key].is_number() ? s[p.key].get<double>() : NAN};
      bar.colour = method_colour(id);
      bar.method = id;
      if (s.contains("intervals") && s["intervals"].contains(p.key) &&
          s["intervals"][p.key].is_object())
        bar.lo = s["intervals"][p.key]["lo"].get<double>(),
        bar.hi = s["intervals"][p.key]["hi"].get<double>();
      bars.push_back(bar);
    }
    h << svg_bars(p.title, p.axis, bars, p.reference);
  }
  h << "</div><p class='note'>Bars: each method's score; whiskers: its 95% interval; the dashed "
       "line: the capture's own value (std: standard deviation; P/B/M: the bilabial phones, "
       "where the lips close).";
  for (const auto& id : r.shown)
    if (shown_label(r.methods, id) != method_label(id))
      h << " The bars of " << html_escape(method_label(id)) << " are also those of "
        << html_escape(shown_label(r.methods, id).substr(method_label(id).size() + 3))
        << " (the same predictions).";
  h << "</p>";
}

/// How the n-gram curves covered the held-out phones.
void coverage_paragraph(std::ostream& h, const ReportData& r) {
  const auto& c = r.ev["coverage"];
  h << "<p>How the paper's n-gram curves covered the held-out phones: "
    << num(100 * c["exact"].get<double>(), 3)
    << "% of the segments by an n-gram of those very phones seen in training, "
    << num(100 * c["class"].get<double>(), 3) << "% by one of their viseme classes, "
    << num(100 * c["pooled"].get<double>(), 3)
    << "% by the curve pooled over all n-grams of its order, "
    << num(100 * c["linear"].get<double>(), 3) << "% by linear interpolation (no curve).</p>";
}

/// The learned curves of the most frequent n-grams, a plot each.
void ngram_plots(std::ostream& h, const ReportData& r) {
  h << "<h2>Learned co-articulation curves (as the paper's Figures 4 and 5)</h2><p>The paper's "
       "n-gram model for the most frequent diphones and triphones of the training data: across "
       "an n-gram, from its first phone's sample to its last's, each curve is the weight "
       "F<sub>i</sub>(t) of phone i's key shape (the paper's F<sub>0</sub>, F<sub>1</sub>, "
       "...): where one phone gives way to the next.</p><div class='plots'>";
  auto ordinal = [](std::size_t k) {
    static const char* const words[] = {"first", "second", "third", "fourth", "fifth"};
    return k < 5 ? std::string(words[k]) : std::to_string(k + 1) + "th";
  };
  for (const auto& g : r.ev["report"]["ngrams"]) {
    std::vector<Series> ss;
    std::string name;
    for (const auto& p : g["phones"]) name += (name.empty() ? "" : "-") + p.get<std::string>();
    std::size_t k = 0;
    for (const auto& curve : g["curves"]) {
      Series s;
      s.name = g["phones"][k].get<std::string>() + ", the " + ordinal(k) + " phone";
      for (std::size_t i = 0; i < curve.size(); ++i)
        s.x.push_back(static_cast<double>(i) / static_cast<double>(curve.size() - 1)),
            s.y.push_back(curve[i].get<double>());
      ss.push_back(std::move(s));
      ++k;
    }
    h << svg_plot(name + " (" + std::to_string(g["count"].get<int>()) + " in training)",
                  "position in the n-gram (0 = first phone's sample, 1 = last's)",
                  "weight of the key shape", ss, 380, 260);
  }
  h << "</div>";
}

/// C(D) of `coart sweep --json`, plotted.
void sweep_section(std::ostream& h, const nlohmann::json& sweep) {
  Series s;
  s.name = "C(D), the total fitting error";
  for (const auto& row : sweep["sweep"])
    s.x.push_back(row["degree"].get<double>()), s.y.push_back(row["C"].get<double>());
  h << "<h2>Total fitting error by polynomial degree (as the paper's Figure 6)</h2><p>C(D): the "
       "error left after fitting every training n-gram's curves with polynomials of degree D. "
       "Where it stops falling, a higher degree buys little.</p>"
    << svg_plot("C(D)", "polynomial degree D", "total fitting error C(D)", {s});
}

/// The player of the held-out phones synthesized (its HTML made by player_section()).
void player_part(std::ostream& h, const ReportData& r, const std::string& player) {
  h << "<h2>The held-out phones, synthesized</h2><p>The model's animation of the held-out "
       "phones ("
    << seconds(r.t0) << "-" << seconds(r.t1)
    << " s, the range scored above) on the rig, as synthesis writes it, played in the "
       "browser. The phone row: the alignment.</p>"
    << player;
}

/// The capture and each method's prediction of the report's channels, a plot a channel.
void trajectory_plots(std::ostream& h, const ReportData& r) {
  h << "<h2>Held-out trajectories</h2><p>The capture (solid black) and each method's prediction "
       "of a few channels over the held-out range.</p><div class='plots'>";
  for (const auto& [name, tr] : r.ev["report"]["trajectories"].items()) {
    std::vector<Series> ss;
    std::vector<std::string> ids = {"truth"};
    for (const auto& id : r.shown) ids.push_back(id);
    for (const auto& id : ids) {
      if (!tr.contains(id)) continue;
      Series s;
      s.name = id == "truth" ? "capture" : shown_label(r.methods, id);
      s.colour = method_colour(id);
      s.method = id;
      s.dashed = id != "truth" && id != r.synthesis;
      for (std::size_t i = 0; i < r.times.size(); ++i)
        s.x.push_back(r.times[i].get<double>()), s.y.push_back(tr[id][i].get<double>());
      ss.push_back(std::move(s));
    }
    h << svg_plot(name, "time in the take (s)", name + " (channel units)", ss, 1150, 280);
  }
  h << "</div>";
}
}  // namespace

std::string report_html(const nlohmann::json& ev, const nlohmann::json* sweep,
                        const std::string& model_path, const std::string& motion_path,
                        const std::string& player = "") {
  const ReportData r(ev);
  std::ostringstream h;
  page_head(h, r, model_path, motion_path);
  scores_table(h, r);
  score_notes(h, r);
  score_bars(h, r);
  coverage_paragraph(h, r);
  ngram_plots(h, r);
  if (sweep) sweep_section(h, *sweep);
  if (!player.empty()) player_part(h, r, player);
  trajectory_plots(h, r);
  h << "</body></html>\n";
  return h.str();
}

namespace {
/// The options of coart report.
struct ReportArgs {
  std::string model, motion, align, range, sweep;
  std::string channels = "jawOpen,mouthClose,mouthFunnel";
  std::string out;
  bool player = false;
  OutputOptions output;  ///< --rig and --target-map for --player
  std::string wav;
  const CLI::Option* channels_given = nullptr;
};

void add_report_options(CLI::App* cmd, ReportArgs& a) {
  cmd->add_option("--model", a.model, "Model file (.coart)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--motion", a.motion, "Held-out motion")->required()->check(CLI::ExistingFile);
  cmd->add_option("--align", a.align, "Its alignment")->required()->check(CLI::ExistingFile);
  cmd->add_option("--range", a.range, "START:END seconds to score");
  cmd->add_option("--sweep", a.sweep, "C(D) from `coart sweep --json` to plot")
      ->check(CLI::ExistingFile);
  a.channels_given = cmd->add_option("--channels", a.channels,
                                     "Channels whose trajectories to plot (comma-separated)")
                         ->capture_default_str();
  cmd->add_option("-o,--output", a.out, "The .html to write")->required();
  cmd->add_flag("--player", a.player,
                "Add a player: the held-out phones synthesized with the model on the rig, "
                "played in the page (three.js, inline)");
  cmd->add_option("--rig", a.output.rig,
                  "Rig .glb for --player (default: the bundled ICT FaceKit head)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--target-map", a.output.target_map, "Its target map, as for synth")
      ->check(CLI::ExistingFile);
  cmd->add_option("--wav", a.wav, "The held-out take's speech, for --player")
      ->check(CLI::ExistingFile);
}

/// --sweep read and checked for what report_html reads, so that a bad file fails before the
/// evaluation.
nlohmann::json read_sweep(const std::string& path) {
  nlohmann::json sw = parse_json(read_file(path), path);
  const auto rows = JsonAt(sw, path)["sweep"];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i]["degree"].number();
    rows[i]["C"].number();
  }
  return sw;
}

/// The evaluation of the report: the model on the held-out motion, with the trajectories of
/// --channels (each a channel of the motion when given).
EvalJob report_job(const ReportArgs& a) {
  EvalJob job;
  job.load_model(a.model);
  job.motion = read_motion_file(a.motion);
  job.phones = read_alignment(a.align);
  if (!a.range.empty()) std::tie(job.range_start, job.range_end) = parse_range(a.range);
  job.report = true;
  for (auto c : split(a.channels, ",", false)) {
    job.report_channels.emplace_back(trim(c));
    const auto& have = job.motion.channels;
    if (a.channels_given->count() > 0 &&
        std::find(have.begin(), have.end(), job.report_channels.back()) == have.end())
      throw OptionError("--channels: '" + job.report_channels.back() + "' is not a channel of " +
                        a.motion);
  }
  return job;
}

/// --player: the phones of the range scored synthesized with the model on the rig, as the
/// player's HTML (`media` holds the speech read before the evaluation).
std::string report_player(const ReportArgs& a, const EvalJob& job, const nlohmann::json& ev,
                          PlayerMedia media, const std::string& script) {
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
  media.glb = animation_glb(run_synth(s), a.output);
  media.glb_path = a.output.rig.empty() ? "ict-mouth.glb" : a.output.rig;
  media.phones = s.phones;
  const auto& times = ev["report"]["times"];  // the timeline: the range scored
  if (!times.empty()) media.range = {times.front().get<double>(), times.back().get<double>()};
  return player_section(media, script);
}

int run_report(const ReportArgs& a) {
  if (std::filesystem::path(a.out).extension() != ".html")
    throw OptionError("-o " + a.out + ": the report is written as .html");
  if (!a.player && (!a.output.rig.empty() || !a.wav.empty() || !a.output.target_map.empty()))
    throw OptionError("--rig, --target-map and --wav go with --player");
  check_outputs_distinct({a.model, a.motion, a.align, a.sweep, a.output.rig, a.wav}, {a.out});
  // the player first: its inputs and its script are checked before the evaluation
  std::string script;
  PlayerMedia media;
  if (a.player) {
    script = player_script();
    media = read_player_media("", a.wav, "");  // the rig is read when it is animated
  }
  nlohmann::json sw;  // read first: a bad sweep file fails before the evaluation
  if (!a.sweep.empty()) sw = read_sweep(a.sweep);
  const EvalJob job = report_job(a);
  const nlohmann::json ev = run_eval(job);
  const std::string section = a.player ? report_player(a, job, ev, std::move(media), script) : "";
  write_file_atomically(
      a.out, report_html(ev, a.sweep.empty() ? nullptr : &sw, a.model, a.motion, section));
  std::printf("wrote %s\n", a.out.c_str());
  return 0;
}
}  // namespace

Action add_report(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "report",
      "One self-contained HTML page: learned curves, C(D), held-out trajectories, scores");
  auto a = std::make_shared<ReportArgs>();
  add_report_options(cmd, *a);
  return [=]() {
    if (!cmd->parsed()) return -1;
    return run_report(*a);
  };
}

}  // namespace coart::tool
