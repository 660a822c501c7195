// The bodies of coart/model/model_file.hpp (core/precompiled.hpp). What does not depend on the
// model type (the phones, the key shapes, the blends, the calibration) is read and written by
// functions of its own, and the n-gram tables by functions of their order and degree only, so
// that each model type adds little code of its own.
#include <coart/model/model_file.hpp>

#include <coart/core/output_set.hpp>
#include <coart/core/text.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

namespace coart {

namespace detail {
class ByteWriter {
 public:
  std::string bytes;
  template <class T>
  void put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // little-endian hosts (checked in load/save)
    bytes.append(b, sizeof(T));
  }
  void str8(const std::string& s) {
    if (s.size() > 255) throw Error("model file: name longer than 255 bytes: " + s.substr(0, 40));
    put<std::uint8_t>(static_cast<std::uint8_t>(s.size()));
    bytes += s;
  }
  static std::uint16_t sat16(std::uint32_t v) {
    return static_cast<std::uint16_t>(std::min<std::uint32_t>(v, 0xFFFF));
  }
};

class ByteReader {
 public:
  ByteReader(std::string_view d, std::string source) : d_(d), src_(std::move(source)) {}
  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, d_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string str8(const char* what) {
    const auto n = get<std::uint8_t>(what);
    need(n, what);
    std::string s(d_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  /// A count whose elements take at least `min_bytes` each: refused when the file cannot hold it.
  std::size_t count(std::size_t n, std::size_t min_bytes, const char* what) {
    if (min_bytes > 0 && n > (d_.size() - pos_) / min_bytes)
      throw ParseError(Location::at_byte(src_, pos_), std::string(what) + ": " + std::to_string(n) +
                                                          " entries cannot fit in the " +
                                                          std::to_string(d_.size() - pos_) +
                                                          " bytes left");
    return n;
  }
  void need(std::size_t n, const char* what) {
    if (n > d_.size() - pos_)
      throw ParseError(Location::at_byte(src_, pos_),
                       std::string("file ends inside ") + what + " (truncated?)");
  }
  /// get<T>, refused naming `what` when the value is not finite.
  template <class T>
  T finite(const std::string& what) {
    const T v = get<T>(what.c_str());
    if (!std::isfinite(v))
      throw ParseError(Location::at_byte(src_, pos_ - sizeof(T)), what + " is not finite");
    return v;
  }
  std::size_t pos() const { return pos_; }
  const std::string& source() const { return src_; }

 private:
  std::string_view d_;
  std::size_t pos_ = 0;
  std::string src_;
};

inline bool little_endian_host() {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}
}  // namespace detail

COART_FUNCTION_BODY
ModelFileHeader peek_model_file(std::string_view bytes, const std::string& source) {
  if (bytes.size() < 16 || bytes.substr(0, 8) != std::string_view(model_file_magic, 8))
    throw ParseError(Location::at_byte(source, 0), "not a coart model file (no COARTMDL magic)");
  detail::ByteReader r(bytes, source);
  r.get<std::array<char, 8>>("the magic");
  ModelFileHeader h;
  h.version = r.get<std::uint32_t>("the version");
  if (h.version < model_file_oldest_version || h.version > model_file_version)
    throw ParseError(Location::at_byte(source, 8), "model file version " +
                                                       std::to_string(h.version) +
                                                       "; this coart reads versions " +
                                                       std::to_string(model_file_oldest_version) +
                                                       " to " + std::to_string(model_file_version));
  h.degree = r.get<std::uint8_t>("the degree");
  h.max_order = r.get<std::uint8_t>("the max order");
  if (h.degree < 1 || h.degree > 8)
    throw ParseError(Location::at_byte(source, 12), "the degree byte is " +
                                                        std::to_string(h.degree) +
                                                        "; a model's degree is 1 to 8 (damaged?)");
  if (h.max_order < 2 || h.max_order > 6)
    throw ParseError(Location::at_byte(source, 13),
                     "the max order byte is " + std::to_string(h.max_order) +
                         "; a model's max order is 2 to 6 (damaged?)");
  return h;
}

/// Checks of a loaded model's fields, each refusing with the field named: every number finite and
/// in its range, names unique and printable, counts consistent. model_from_bytes runs them after
/// reading, so a file whose checksum holds but whose content does not (crafted, or written by a
/// broken writer) is refused instead of yielding NaN scores, empty cells or silence.
namespace detail {
inline void model_field_check(bool ok, const std::string& source, const std::string& field,
                              const std::string& what) {
  if (!ok) throw ParseError(Location{source}, field + ": " + what);
}

inline void validate_model_number(double v, double lo, double hi, const std::string& source,
                                  const std::string& field) {
  model_field_check(std::isfinite(v) && v >= lo && v <= hi, source, field,
                    "must be a finite number in [" + detail::format_number(lo) + ", " +
                        detail::format_number(hi) + "], not " + detail::format_number(v));
}

/// Names: non-empty, printable ASCII without spaces, unique (ignoring case with `ignore_case`:
/// phones and classes are looked up so).
inline void validate_model_names(const std::vector<std::string>& names, const std::string& source,
                                 const std::string& field, bool ignore_case) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string f = field + "[" + std::to_string(i) + "]";
    model_field_check(!names[i].empty(), source, f, "empty name");
    for (unsigned char ch : names[i])
      model_field_check(ch > 32 && ch < 127, source, f, "not a printable name without spaces");
    for (std::size_t k = 0; k < i; ++k)
      model_field_check(ignore_case ? !equals_ci(names[k], names[i]) : names[k] != names[i], source,
                        f, "'" + names[i] + "' repeats " + field + "[" + std::to_string(k) + "]");
  }
}

template <class Derived>
void validate_model_matrix(const Eigen::DenseBase<Derived>& m, const std::string& source,
                           const std::string& field) {
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      model_field_check(std::isfinite(m(r, c)), source,
                        field + "[" + std::to_string(r) + "][" + std::to_string(c) + "]",
                        "not a finite number");
}

COART_FUNCTION
void validate_model_info(const ModelInfo& info, const std::string& source) {
  validate_model_number(info.shrink, 0, 1e9, source, "lambda (shrink)");
  validate_model_number(info.lag, -5, 5, source, "lag");
  validate_model_number(info.pca_covered, 0, 1, source, "PCA coverage");
  validate_model_number(info.cm_theta, 1e-3, 1e4, source, "Cohen-Massaro theta");
  validate_model_number(info.cm_c, 0.05, 10, source, "Cohen-Massaro exponent");
  validate_model_number(info.blend_ridge, 0, 1e9, source, "blend ridge");
  model_field_check(!info.phones.empty(), source, "phones", "no phones");
  validate_model_names(info.phones, source, "phones", true);
  validate_model_names(info.classes, source, "classes", true);
  if (info.key_shapes) {
    const auto& ks = *info.key_shapes;
    model_field_check(!ks.channels.empty(), source, "key shapes", "0 channels");
    validate_model_names(ks.channels, source, "key-shape channels", false);
    model_field_check(ks.pca_basis.cols() <= ks.pca_basis.rows(), source, "PCA dimensions",
                      std::to_string(ks.pca_basis.cols()) + " for " +
                          std::to_string(ks.pca_basis.rows()) + " channels");
    validate_model_matrix(ks.pca_mean, source, "PCA mean");
    validate_model_matrix(ks.pca_basis, source, "PCA basis");
    // a phone never seen in training has a row of NaN (read_key_shapes counts it 0 samples);
    // any other row is finite, and some phone was seen
    bool sampled = false;
    for (Eigen::Index p = 0; p < ks.means.rows(); ++p) {
      if (ks.means.row(p).array().isNaN().all()) continue;
      sampled = true;
      validate_model_matrix(
          ks.means.row(p), source,
          "key shape of phone '" + info.phones[static_cast<std::size_t>(p)] + "'");
    }
    model_field_check(sampled || ks.means.rows() == 0, source, "key shapes",
                      "no phone has a key shape (every phone mean is NaN)");
    if (ks.solved.size() > 0) {
      validate_model_number(ks.solved_ridge, 0, 1e9, source, "key-shape ridge");
      validate_model_matrix(ks.solved, source, "solved key shapes");
    }
  }
  std::vector<std::string> blends;
  for (const auto& b : info.blends) blends.push_back(b.name());
  validate_model_names(blends, source, "blends", false);
}

/// Why an n-gram entry is refused ("" when it is not): its fitting error or a coefficient.
template <int N, int D>
const char* bad_entry(const NgramEntry<N, D>& e) {
  if (!(std::isfinite(e.error) && e.error >= 0))
    return "the fitting error is not a finite number >= 0";
  for (const auto& c : e.curves)
    for (int k = 0; k <= D; ++k)
      if (!std::isfinite(c.coeffs()[k])) return "a curve coefficient is not finite";
  return "";
}

/// The n-gram named as a message names it: "the 3-gram (a b c)", "the class 2-gram (V1 V2)".
COART_FUNCTION
std::string ngram_field(const std::string& kind, int order, const std::uint16_t* ids,
                        const std::vector<std::string>& names) {
  std::string key;
  for (int j = 0; j < order; ++j) key += (key.empty() ? "" : " ") + names[ids[j]];
  return kind + std::to_string(order) + "-gram (" + key + ")";
}

/// Every curve coefficient and fitting error of one order finite; class n-gram keys within the
/// classes. Of the order and degree only, not of the model type: the model types of every max
/// order share it; the field is named only for the message.
template <int N, int D>
void validate_order(const NgramEntry<N, D>& pooled, const NgramTable<N, D>& table,
                    const NgramTable<N, D>& class_table, const CurveInfo& info,
                    const std::string& source) {
  if (const char* why = bad_entry(pooled); *why)
    model_field_check(false, source, "the pooled " + std::to_string(N) + "-gram", why);
  for (const auto& [k, e] : table)
    if (const char* why = bad_entry(e); *why)
      model_field_check(false, source, ngram_field("the ", N, k.data(), info.phones), why);
  for (const auto& [k, e] : class_table) {
    for (auto c : k)
      model_field_check(c < info.classes.size(), source, "a class " + std::to_string(N) + "-gram",
                        "class id " + std::to_string(c) + " out of range");
    if (const char* why = bad_entry(e); *why)
      model_field_check(false, source, ngram_field("the class ", N, k.data(), info.classes), why);
  }
}

template <class M>
void validate_model_curves(const M& m, const std::string& source) {
  M::for_each_order([&](auto order) {
    constexpr int N = decltype(order)::value;
    validate_order<N, M::degree>(m.template pooled<N>(), m.template table<N>(),
                                 m.template class_table<N>(), m.info, source);
  });
}
}  // namespace detail

namespace detail {
/// The training figures, the phone set and the viseme classes.
COART_FUNCTION
void write_model_phones(ByteWriter& w, const ModelInfo& info) {
  w.put<double>(info.shrink);
  w.put<double>(info.lag);
  w.put<std::uint16_t>(static_cast<std::uint16_t>(info.pca_dims));
  w.put<double>(info.pca_covered);
  w.put<std::uint32_t>(info.training_frames);
  w.put<std::uint32_t>(info.training_phones);
  w.put<std::uint16_t>(static_cast<std::uint16_t>(info.phones.size()));
  for (const auto& p : info.phones) w.str8(p);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(info.classes.size()));
  for (const auto& c : info.classes) w.str8(c);
  for (std::size_t p = 0; p < info.phones.size(); ++p)
    w.put<std::uint8_t>(p < info.class_of.size() ? info.class_of[p] : 0);
}

/// The tables of one order: the pooled entry, the exact table, the class table (of the order and
/// degree only: the model types of every max order share it).
template <int N, int D>
void write_order(ByteWriter& w, const NgramEntry<N, D>& pooled, const NgramTable<N, D>& table,
                 const NgramTable<N, D>& class_table) {
  auto entry = [&](const NgramEntry<N, D>& e) {
    w.put<float>(static_cast<float>(e.error));
    w.put<std::uint16_t>(ByteWriter::sat16(e.count));
    w.put<std::uint16_t>(ByteWriter::sat16(e.points));
    for (const auto& c : e.curves)
      for (int k = 0; k <= D; ++k) w.put<float>(static_cast<float>(c.coeffs()[k]));
  };
  entry(pooled);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(table.size()));
  for (const auto& [k, e] : table) {
    for (auto p : k) w.put<std::uint16_t>(p);
    entry(e);
  }
  w.put<std::uint32_t>(static_cast<std::uint32_t>(class_table.size()));
  for (const auto& [k, e] : class_table) {
    for (auto c : k) w.put<std::uint8_t>(static_cast<std::uint8_t>(c));
    entry(e);
  }
}

/// The key shapes (channels, PCA, sample counts, phone means), flagged.
COART_FUNCTION
void write_key_shapes(ByteWriter& w, const ModelInfo& info) {
  w.put<std::uint8_t>(info.key_shapes ? 1 : 0);
  if (info.key_shapes) {
    const auto& ks = *info.key_shapes;
    w.put<std::uint16_t>(static_cast<std::uint16_t>(ks.channels.size()));
    for (const auto& c : ks.channels) w.str8(c);
    w.put<std::uint16_t>(static_cast<std::uint16_t>(ks.pca_basis.cols()));
    for (Eigen::Index i = 0; i < ks.pca_mean.size(); ++i)
      w.put<float>(static_cast<float>(ks.pca_mean[i]));
    for (Eigen::Index i = 0; i < ks.pca_basis.size(); ++i)
      w.put<float>(static_cast<float>(ks.pca_basis.data()[i]));
    for (std::size_t p = 0; p < info.phones.size(); ++p)
      w.put<std::uint32_t>(p < ks.counts.size() ? ks.counts[p] : 0);
    for (Eigen::Index p = 0; p < ks.means.rows(); ++p)
      for (Eigen::Index c = 0; c < ks.means.cols(); ++c)
        w.put<float>(static_cast<float>(ks.means(p, c)));
  }
}

/// Version 2: the Cohen-Massaro parameters; version 3: the solved key shapes, flagged.
COART_FUNCTION
void write_solved_keys(ByteWriter& w, const ModelInfo& info) {
  w.put<double>(info.cm_theta);  // version 2
  w.put<double>(info.cm_c);
  const bool solved = info.key_shapes && info.key_shapes->solved.size() > 0;  // version 3
  w.put<std::uint8_t>(solved ? 1 : 0);
  if (solved) {
    const auto& ks = *info.key_shapes;
    if (ks.solved.rows() != static_cast<Eigen::Index>(info.phones.size()) ||
        ks.solved.cols() != static_cast<Eigen::Index>(ks.channels.size()))
      throw DimensionError("model file: solved key shapes are not #phones by #channels");
    w.put<double>(ks.solved_ridge);
    for (Eigen::Index p = 0; p < ks.solved.rows(); ++p)
      for (Eigen::Index c = 0; c < ks.solved.cols(); ++c)
        w.put<float>(static_cast<float>(ks.solved(p, c)));
  }
}

/// Version 4: the blends (version 5: with their gains and articulation).
COART_FUNCTION
void write_blends(ByteWriter& w, const ModelInfo& info) {
  w.put<double>(info.blend_ridge);  // version 4
  if (info.blends.size() > 255) throw Error("model file: more than 255 blends");
  w.put<std::uint8_t>(static_cast<std::uint8_t>(info.blends.size()));
  for (const auto& b : info.blends) {
    w.str8(b.name());
    w.put<std::uint8_t>(b.linear ? 1 : 0);
    for (const auto* v : {&b.dominance.alpha, &b.dominance.theta, &b.dominance.c,
                          &b.dominance.timing, &b.dominance.undershoot}) {
      if (v->size() > 255) throw Error("model file: a dominance parameter has > 255 values");
      w.put<std::uint8_t>(static_cast<std::uint8_t>(v->size()));
      for (double x : *v) w.put<double>(x);
    }
    w.put<double>(b.dominance.window);
    w.put<double>(b.dominance.reference_duration);
    const bool keys = b.keys.size() > 0;
    if (keys &&
        (!info.key_shapes || b.keys.rows() != static_cast<Eigen::Index>(info.phones.size()) ||
         b.keys.cols() != static_cast<Eigen::Index>(info.key_shapes->channels.size())))
      throw DimensionError("model file: blend '" + b.name() +
                           "' key shapes are not #phones by #channels");
    w.put<std::uint8_t>(keys ? 1 : 0);
    for (Eigen::Index p = 0; keys && p < b.keys.rows(); ++p)
      for (Eigen::Index c = 0; c < b.keys.cols(); ++c)
        w.put<float>(static_cast<float>(b.keys(p, c)));
    if (!keys) continue;
    const bool gain = b.gain.size() > 0;  // version 5
    if (gain && b.gain.size() != b.keys.cols())
      throw DimensionError("model file: blend '" + b.name() + "' gain is not #channels");
    w.put<std::uint8_t>(gain ? 1 : 0);
    for (Eigen::Index c = 0; c < b.gain.size(); ++c) w.put<float>(static_cast<float>(b.gain[c]));
    if (gain) w.put<double>(b.articulation);
  }
}

/// Version 5: the channel range; version 6: the recording frame; version 7: the context keys.
COART_FUNCTION
void write_calibration(ByteWriter& w, const ModelInfo& info) {
  const bool range = info.key_shapes && info.key_shapes->lo.size() > 0;  // version 5
  if (range &&
      (info.key_shapes->lo.size() != static_cast<Eigen::Index>(info.key_shapes->channels.size()) ||
       info.key_shapes->hi.size() != info.key_shapes->lo.size()))
    throw DimensionError("model file: the channel range is not #channels");
  w.put<std::uint8_t>(range ? 1 : 0);
  for (const auto* v : {&info.key_shapes->lo, &info.key_shapes->hi})
    for (Eigen::Index c = 0; range && c < v->size(); ++c) w.put<float>(static_cast<float>((*v)[c]));
  const bool framed = info.key_shapes && !info.key_shapes->frame.empty();  // version 6
  if (framed) {
    const auto& f = info.key_shapes->frame;
    const auto c = static_cast<Eigen::Index>(info.key_shapes->channels.size());
    if (f.offset.size() != c || f.scale.size() != c)
      throw DimensionError("model file: the recording frame is not #channels");
  }
  w.put<std::uint8_t>(framed ? static_cast<std::uint8_t>(info.key_shapes->frame.centre) : 0);
  for (const auto* v : {&info.key_shapes->frame.offset, &info.key_shapes->frame.scale})
    for (Eigen::Index c = 0; framed && c < v->size(); ++c) w.put<double>((*v)[c]);
  const ContextKeys* context =
      info.key_shapes && !info.key_shapes->context.empty() ? &info.key_shapes->context : nullptr;
  w.put<std::uint8_t>(context ? 1 : 0);  // version 7
  if (context) {
    context->validate(info.phones.size(),
                      static_cast<Eigen::Index>(info.key_shapes->channels.size()));
    w.put<double>(context->shrink);
    w.put<std::uint32_t>(static_cast<std::uint32_t>(context->keys.size()));
    for (std::size_t i = 0; i < context->keys.size(); ++i) {
      for (std::uint16_t v : context->keys[i]) w.put<std::uint16_t>(v);
      w.put<std::uint32_t>(context->counts[i]);
      for (Eigen::Index c = 0; c < context->offsets.cols(); ++c)
        w.put<float>(static_cast<float>(context->offsets(static_cast<Eigen::Index>(i), c)));
    }
  }
}

}  // namespace detail

template <class M>
std::string model_to_bytes(const M& m) {
  if (!detail::little_endian_host())
    throw Error("model file: big-endian hosts are not supported yet");
  detail::ByteWriter w;
  w.bytes.append(model_file_magic, 8);
  w.put<std::uint32_t>(model_file_version);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(M::degree));
  w.put<std::uint8_t>(static_cast<std::uint8_t>(M::max_order));
  w.put<std::uint16_t>(0);
  detail::write_model_phones(w, m.info);
  M::for_each_order([&](auto order) {
    constexpr int N = decltype(order)::value;
    detail::write_order<N, M::degree>(w, m.template pooled<N>(), m.template table<N>(),
                                      m.template class_table<N>());
  });
  detail::write_key_shapes(w, m.info);
  detail::write_solved_keys(w, m.info);
  detail::write_blends(w, m.info);
  detail::write_calibration(w, m.info);
  w.put<std::uint32_t>(detail::crc32(w.bytes));
  return w.bytes;
}

namespace detail {
/// A section that needs the key shapes, just after its flag (at r.pos() - 1): ParseError when
/// the file has none.
COART_FUNCTION
void require_key_shapes(const ModelInfo& info, const ByteReader& r, const std::string& source,
                        const std::string& what) {
  if (!info.key_shapes)
    throw ParseError(Location::at_byte(source, r.pos() - 1),
                     what + " without the key-shape channels");
}

/// The training figures, the phone set and the viseme classes (a phone's class checked).
COART_FUNCTION
void read_model_phones(ByteReader& r, ModelInfo& info, const std::string& source) {
  info.shrink = r.get<double>("lambda");
  info.lag = r.get<double>("the lag");
  info.pca_dims = r.get<std::uint16_t>("the PCA dimensions");
  info.pca_covered = r.get<double>("the PCA coverage");
  // files written before coverage was clamped may hold 1 plus a few ulps
  if (info.pca_covered > 1 && info.pca_covered < 1 + 1e-9) info.pca_covered = 1;
  info.training_frames = r.get<std::uint32_t>("the frame count");
  info.training_phones = r.get<std::uint32_t>("the phone count");
  const std::size_t phones = r.count(r.get<std::uint16_t>("the phone count"), 1, "phones");
  for (std::size_t p = 0; p < phones; ++p) info.phones.push_back(r.str8("a phone name"));
  const std::size_t classes = r.count(r.get<std::uint8_t>("the class count"), 1, "classes");
  for (std::size_t c = 0; c < classes; ++c) info.classes.push_back(r.str8("a class name"));
  for (std::size_t p = 0; p < phones; ++p) {
    const auto c = r.get<std::uint8_t>("a phone class");
    if (c >= classes && classes > 0)
      throw ParseError(Location::at_byte(source, r.pos() - 1), "phone class out of range");
    info.class_of.push_back(c);
  }
}

/// The tables of one order: the pooled entry, the exact table (phone ids checked), the class
/// table (of the order and degree only: the model types of every max order share it).
template <int N, int D>
void read_order(ByteReader& r, NgramEntry<N, D>& pooled, NgramTable<N, D>& table,
                NgramTable<N, D>& class_table, std::size_t phones, const std::string& source) {
  constexpr std::size_t entry_bytes = 8 + N * (D + 1) * 4;
  auto entry = [&] {
    NgramEntry<N, D> e;
    e.error = r.get<float>("an entry");
    e.count = r.get<std::uint16_t>("an entry");
    e.points = r.get<std::uint16_t>("an entry");
    for (auto& c : e.curves)
      for (int k = 0; k <= D; ++k) c.coeffs()[k] = r.get<float>("curve coefficients");
    return e;
  };
  pooled = entry();
  const std::size_t exact =
      r.count(r.get<std::uint32_t>("an n-gram count"), N * 2 + entry_bytes, "n-grams");
  // in bulk: a file in any key order loads in O(n log n) (of equal keys the last one stays)
  std::vector<typename NgramTable<N, D>::value_type> entries;
  entries.reserve(exact);
  for (std::size_t i = 0; i < exact; ++i) {
    NgramKey<N> k;
    for (auto& p : k) {
      p = r.get<std::uint16_t>("an n-gram key");
      if (p >= phones)
        throw ParseError(Location::at_byte(source, r.pos() - 2),
                         "phone id " + std::to_string(p) + " out of range");
    }
    entries.emplace_back(k, entry());
  }
  table.assign(std::move(entries));
  const std::size_t cls =
      r.count(r.get<std::uint32_t>("a class n-gram count"), N + entry_bytes, "class n-grams");
  entries.clear();
  entries.reserve(cls);
  for (std::size_t i = 0; i < cls; ++i) {
    NgramKey<N> k;
    for (auto& c : k) c = r.get<std::uint8_t>("a class n-gram key");
    entries.emplace_back(k, entry());
  }
  class_table.assign(std::move(entries));
}

/// The key shapes (channels, PCA, sample counts, phone means), when the flag says so.
COART_FUNCTION
std::optional<ModelInfo::KeyShapes> read_key_shapes(ByteReader& r, std::size_t phones) {
  if (!r.get<std::uint8_t>("the key-shape flag")) return std::nullopt;
  ModelInfo::KeyShapes ks;
  const std::size_t c = r.count(r.get<std::uint16_t>("the channel count"), 1, "channels");
  if (c == 0)
    throw ParseError(Location::at_byte(r.source(), r.pos() - 2), "key shapes: 0 channels");
  for (std::size_t i = 0; i < c; ++i) ks.channels.push_back(r.str8("a channel name"));
  const std::size_t k = r.get<std::uint16_t>("the PCA dimensions");
  r.count(c * (k + 1) + phones * (c + 1), 4, "key shapes");
  const auto ci = static_cast<Eigen::Index>(c), ki = static_cast<Eigen::Index>(k);
  ks.pca_mean.resize(ci);
  for (Eigen::Index i = 0; i < ci; ++i) ks.pca_mean[i] = r.get<float>("the PCA mean");
  ks.pca_basis.resize(ci, ki);
  for (Eigen::Index i = 0; i < ks.pca_basis.size(); ++i)
    ks.pca_basis.data()[i] = r.get<float>("the PCA basis");
  for (std::size_t p = 0; p < phones; ++p)
    ks.counts.push_back(r.get<std::uint32_t>("a sample count"));
  ks.means.resize(static_cast<Eigen::Index>(phones), ci);
  for (Eigen::Index p = 0; p < ks.means.rows(); ++p) {
    for (Eigen::Index j = 0; j < ci; ++j) ks.means(p, j) = r.get<float>("a key shape");
    // a mean of NaN is a phone never sampled, whatever the count says (files a writer spoiled
    // so, or made before the count was kept with it): never a NaN key
    if (ks.means.row(p).array().isNaN().all()) ks.counts[static_cast<std::size_t>(p)] = 0;
  }
  return ks;
}

/// Version 3: the solved key shapes, when the flag says so (they need the key-shape channels).
COART_FUNCTION
void read_solved_keys(ByteReader& r, ModelInfo& info, const std::string& source) {
  if (!r.get<std::uint8_t>("the solved key-shape flag")) return;
  require_key_shapes(info, r, source, "solved key shapes");
  const std::size_t phones = info.phones.size();
  auto& ks = *info.key_shapes;
  ks.solved_ridge = r.get<double>("the key-shape ridge");
  r.count(phones * ks.channels.size(), 4, "solved key shapes");
  ks.solved.resize(static_cast<Eigen::Index>(phones), ks.means.cols());
  for (Eigen::Index p = 0; p < ks.solved.rows(); ++p)
    for (Eigen::Index j = 0; j < ks.solved.cols(); ++j)
      ks.solved(p, j) = r.get<float>("a solved key shape");
}

/// One blend of version 4 (and its gains, version 5): name, kind, dominance (validated), and
/// its key shapes when the flag says so.
COART_FUNCTION
ModelInfo::Blend read_blend(ByteReader& r, const ModelInfo& info, std::uint32_t version,
                            const std::string& source) {
  const std::size_t phones = info.phones.size(), classes = info.classes.size();
  ModelInfo::Blend b;
  const std::size_t at = r.pos();
  const std::string name = r.str8("a blend name");
  const std::optional<BlendMethod> method = parse_blend_method(name);
  if (!method) {
    std::string shown;  // unprintable bytes as '?'
    for (const unsigned char ch : name) shown += ch > 32 && ch < 127 ? static_cast<char>(ch) : '?';
    throw ParseError(Location::at_byte(source, at),
                     "blend '" + shown +
                         "' is not a blending method (linear, cohen_massaro_shared, cohen_massaro "
                         "or dominance)");
  }
  b.method = *method;
  b.linear = r.get<std::uint8_t>("a blend kind") != 0;
  for (auto* v : {&b.dominance.alpha, &b.dominance.theta, &b.dominance.c, &b.dominance.timing,
                  &b.dominance.undershoot}) {
    const std::size_t n = r.count(r.get<std::uint8_t>("a dominance count"), 8, "values");
    v->clear();
    for (std::size_t k = 0; k < n; ++k) v->push_back(r.get<double>("a dominance value"));
  }
  b.dominance.window = r.get<double>("the dominance window");
  b.dominance.reference_duration = r.get<double>("the reference duration");
  try {
    if (!b.linear) b.dominance.validate(std::max<std::size_t>(classes, 1), "blend " + b.name());
  } catch (const OptionError& e) {
    throw ParseError(Location::at_byte(source, at), e.what());
  }
  if (!r.get<std::uint8_t>("a blend key-shape flag")) return b;
  require_key_shapes(info, r, source, "blend key shapes");
  r.count(phones * info.key_shapes->channels.size(), 4, "blend key shapes");
  b.keys.resize(static_cast<Eigen::Index>(phones),
                static_cast<Eigen::Index>(info.key_shapes->channels.size()));
  for (Eigen::Index p = 0; p < b.keys.rows(); ++p)
    for (Eigen::Index j = 0; j < b.keys.cols(); ++j) {
      b.keys(p, j) = r.get<float>("a blend key shape");
      if (!std::isfinite(b.keys(p, j)))
        throw ParseError(Location::at_byte(source, r.pos() - 4),
                         "blend '" + b.name() + "': a key shape value is not finite");
    }
  if (version >= 5 && r.get<std::uint8_t>("a blend gain flag")) {
    r.count(static_cast<std::size_t>(b.keys.cols()), 4, "blend gains");
    b.gain.resize(b.keys.cols());
    for (Eigen::Index c = 0; c < b.gain.size(); ++c)
      b.gain[c] = r.finite<float>("blend '" + b.name() + "': a gain");
    b.articulation = r.finite<double>("blend '" + b.name() + "': the articulation");
    if (!(b.articulation > 0))
      throw ParseError(Location::at_byte(source, r.pos() - 8),
                       "blend '" + b.name() + "': the articulation must be > 0");
  }
  return b;
}

/// Version 5: the channel range, when the flag says so (finite, lo <= hi).
COART_FUNCTION
void read_channel_range(ByteReader& r, ModelInfo& info, const std::string& source) {
  if (!r.get<std::uint8_t>("the channel-range flag")) return;
  require_key_shapes(info, r, source, "a channel range");
  auto& ks = *info.key_shapes;
  const auto c = static_cast<Eigen::Index>(ks.channels.size());
  r.count(2 * ks.channels.size(), 4, "the channel range");
  ks.lo.resize(c);
  ks.hi.resize(c);
  for (auto* v : {&ks.lo, &ks.hi})
    for (Eigen::Index i = 0; i < c; ++i) (*v)[i] = r.finite<float>("the channel range");
  for (Eigen::Index i = 0; i < c; ++i)
    if (!(ks.lo[i] <= ks.hi[i]))
      throw ParseError(Location::at_byte(source, r.pos()),
                       "the channel range of '" + ks.channels[static_cast<std::size_t>(i)] +
                           "' is empty (lo > hi)");
}

/// Version 6: the recording frame the training takes were moved to (0: none).
COART_FUNCTION
void read_recording_frame(ByteReader& r, ModelInfo& info, const std::string& source) {
  const auto centre = r.get<std::uint8_t>("the normalization");
  if (centre == 0) return;
  if (centre != static_cast<std::uint8_t>(Centre::mean) &&
      centre != static_cast<std::uint8_t>(Centre::rest))
    throw ParseError(Location::at_byte(source, r.pos() - 1),
                     "normalization " + std::to_string(centre) + ": expected 0, 2 or 3");
  require_key_shapes(info, r, source, "a recording frame");
  auto& f = info.key_shapes->frame;
  const auto c = static_cast<Eigen::Index>(info.key_shapes->channels.size());
  r.count(2 * info.key_shapes->channels.size(), 8, "the recording frame");
  f.centre = static_cast<Centre>(centre);
  f.offset.resize(c);
  f.scale.resize(c);
  for (Eigen::Index i = 0; i < c; ++i) f.offset[i] = r.finite<double>("the recording offset");
  for (Eigen::Index i = 0; i < c; ++i) {
    f.scale[i] = r.finite<double>("the recording scale");
    if (!(f.scale[i] > 0))
      throw ParseError(Location::at_byte(source, r.pos() - 8),
                       "the recording scale of '" +
                           info.key_shapes->channels[static_cast<std::size_t>(i)] +
                           "' must be > 0");
  }
}

/// Version 7: the context-dependent key offsets (0: none).
COART_FUNCTION
void read_context_keys(ByteReader& r, ModelInfo& info, const std::string& source) {
  if (r.get<std::uint8_t>("the context-key flag") == 0) return;
  require_key_shapes(info, r, source, "context keys");
  ContextKeys& ck = info.key_shapes->context;
  ck.shrink = r.finite<double>("the context-key lambda");
  const std::size_t n = r.get<std::uint32_t>("the context count");
  const std::size_t c = info.key_shapes->channels.size();
  r.count(n, 3 * 2 + 4 + 4 * c, "the context keys");
  ck.offsets.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(c));
  for (std::size_t i = 0; i < n; ++i) {
    ContextKeys::Key k;
    for (auto& v : k) v = r.get<std::uint16_t>("a context phone");
    ck.keys.push_back(k);
    ck.counts.push_back(r.get<std::uint32_t>("a context count"));
    for (std::size_t j = 0; j < c; ++j)
      ck.offsets(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          r.finite<float>("a context offset");
  }
  try {
    ck.validate(info.phones.size(), static_cast<Eigen::Index>(c));
  } catch (const DimensionError& e) {
    throw ParseError(Location::at_byte(source, r.pos()), std::string(e.what()).substr(7));
  }
}

/// Everything after the n-gram tables (the key shapes, the baseline, the blends, the calibration:
/// what the file's version holds), then no byte left before the checksum at `end`.
COART_FUNCTION
void read_model_bundle(ByteReader& r, ModelInfo& info, std::uint32_t version, std::size_t end,
                       const std::string& source) {
  info.key_shapes = read_key_shapes(r, info.phones.size());
  if (version >= 2) {
    info.cm_theta = r.get<double>("the Cohen-Massaro theta");
    info.cm_c = r.get<double>("the Cohen-Massaro exponent");
  }
  if (version >= 3) read_solved_keys(r, info, source);
  if (version >= 4) {
    info.blend_ridge = r.get<double>("the blend ridge");
    const std::size_t nb = r.get<std::uint8_t>("the blend count");
    for (std::size_t i = 0; i < nb; ++i)
      info.blends.push_back(read_blend(r, info, version, source));
  }
  if (version >= 5) read_channel_range(r, info, source);
  if (version >= 6) read_recording_frame(r, info, source);
  if (version >= 7) read_context_keys(r, info, source);
  if (r.pos() != end)
    throw ParseError(Location::at_byte(source, r.pos()),
                     std::to_string(end - r.pos()) + " unexpected bytes after the model");
}
}  // namespace detail

template <class M>
M model_from_bytes(std::string_view bytes, const std::string& source) {
  constexpr int D = M::degree;
  const ModelFileHeader h = peek_model_file(bytes, source);
  if (h.degree != D || h.max_order != M::max_order)
    throw ParseError(Location{source}, "model has degree " + std::to_string(h.degree) +
                                           " and max order " + std::to_string(h.max_order) +
                                           "; expected degree " + std::to_string(D) +
                                           " and max order " + std::to_string(M::max_order));
  if (bytes.size() < 20)
    throw ParseError(Location::at_byte(source, bytes.size()), "truncated model file");
  std::uint32_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
  if (detail::crc32(bytes.substr(0, bytes.size() - 4)) != stored)
    throw ParseError(Location{source}, "checksum mismatch: the model file is damaged or truncated");
  detail::ByteReader r(bytes.substr(0, bytes.size() - 4), source);
  r.get<std::array<char, 8>>("the magic");
  r.get<std::uint32_t>("the version");
  r.get<std::uint8_t>("the degree");
  r.get<std::uint8_t>("the max order");
  r.get<std::uint16_t>("the flags");
  M m;
  auto& info = m.info;
  detail::read_model_phones(r, info, source);
  M::for_each_order([&](auto order) {
    constexpr int N = decltype(order)::value;
    detail::read_order<N, D>(r, m.template pooled<N>(), m.template table<N>(),
                             m.template class_table<N>(), info.phones.size(), source);
  });
  detail::read_model_bundle(r, info, h.version, bytes.size() - 4, source);
  detail::validate_model_info(m.info, source);
  detail::validate_model_curves(m, source);
  return m;
}

namespace detail {
COART_FUNCTION_BODY
std::string read_model_file(const std::string& path) { return read_file(path); }

COART_FUNCTION_BODY
void write_model_file(const std::string& path, std::string_view bytes) {
  write_file_atomically(path, bytes);
}
}  // namespace detail

#ifdef COART_PRECOMPILED
#define COART_DETAIL_INSTANCES(D, N)                                                      \
  template std::string model_to_bytes(const Model<Degree<D>, MaxOrder<N>>&);              \
  template Model<Degree<D>, MaxOrder<N>> model_from_bytes<Model<Degree<D>, MaxOrder<N>>>( \
      std::string_view, const std::string&);
COART_MODEL_GRID(COART_DETAIL_INSTANCES)
#undef COART_DETAIL_INSTANCES
#endif
}  // namespace coart
