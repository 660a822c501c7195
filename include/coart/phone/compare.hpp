#pragma once
/// \file compare.hpp
/// How close one phone alignment is to a reference: phone error rate and boundary accuracy.
///
/// Silences are left out (aligners place optional pauses differently); the remaining phones of
/// both sequences are matched by a minimum edit-distance alignment over phone ids (substitution,
/// insertion, deletion: cost 1 each). The phone error rate is edits / reference phones. Every
/// phone matched with the same id that overlaps its reference phone in time contributes two
/// boundaries, its start and its end: hypothesis time - reference time, in seconds.
///
/// Example:
///     auto ref = coart::read_alignment("take.TextGrid");
///     auto c = coart::compare_alignments(ref, aligned.phones);
///     std::printf("median %.1f ms, %.0f%% within 20 ms\n", 1e3 * c.median(), 100 *
///     c.within(0.02));

#include <coart/phone/alignment.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace coart {

struct AlignmentComparison {
  std::size_t reference_phones = 0;   ///< non-silence phones in the reference
  std::size_t hypothesis_phones = 0;  ///< non-silence phones in the hypothesis
  std::size_t edits = 0;              ///< substitutions + insertions + deletions
  std::size_t matched = 0;            ///< phones matched with the same id, overlapping
  std::vector<double> errors;         ///< signed boundary differences (hypothesis - reference), s

  double phone_error_rate() const {
    return reference_phones ? static_cast<double>(edits) / static_cast<double>(reference_phones)
                            : 0;
  }
  /// Median |difference|, seconds (NaN without boundaries).
  double median() const {
    if (errors.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::vector<double> a;
    for (double e : errors) a.push_back(std::abs(e));
    std::nth_element(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2), a.end());
    return a[a.size() / 2];
  }
  /// Mean signed difference, seconds: a constant bias of the hypothesis.
  double bias() const {
    double s = 0;
    for (double e : errors) s += e;
    return errors.empty() ? 0 : s / static_cast<double>(errors.size());
  }
  /// Share of boundaries with |difference| <= tolerance seconds.
  double within(double tolerance) const {
    std::size_t n = 0;
    for (double e : errors) n += std::abs(e) <= tolerance + 1e-9;
    return errors.empty() ? 0 : static_cast<double>(n) / static_cast<double>(errors.size());
  }
  /// Pool another comparison's counts and boundaries into this one.
  void add(const AlignmentComparison& o) {
    reference_phones += o.reference_phones;
    hypothesis_phones += o.hypothesis_phones;
    edits += o.edits;
    matched += o.matched;
    errors.insert(errors.end(), o.errors.begin(), o.errors.end());
  }
};

/// Compare `hyp` with `ref` (both mapped to the same phone set; silence is id 0).
inline AlignmentComparison compare_alignments(const PhoneSequence& ref, const PhoneSequence& hyp,
                                              const PhoneSet& set = PhoneSet::arpabet()) {
  std::vector<const TimedPhone*> r, h;
  for (const auto& p : ref.phones)
    if (!set.is_silence(p.id)) r.push_back(&p);
  for (const auto& p : hyp.phones)
    if (!set.is_silence(p.id)) h.push_back(&p);
  const std::size_t n = r.size(), m = h.size();
  // edit distance table, (n+1) x (m+1)
  std::vector<std::size_t> d((n + 1) * (m + 1));
  auto at = [&](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= m; ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j)
      at(i, j) = std::min({at(i - 1, j - 1) + (r[i - 1]->id == h[j - 1]->id ? 0u : 1u),
                           at(i - 1, j) + 1, at(i, j - 1) + 1});
  AlignmentComparison c;
  c.reference_phones = n;
  c.hypothesis_phones = m;
  c.edits = at(n, m);
  for (std::size_t i = n, j = m; i > 0 && j > 0;) {
    const bool same = r[i - 1]->id == h[j - 1]->id;
    if (at(i, j) == at(i - 1, j - 1) + (same ? 0u : 1u)) {
      // a boundary counts only for phones matched by name that also overlap in time
      if (same && h[j - 1]->start < r[i - 1]->end && r[i - 1]->start < h[j - 1]->end) {
        ++c.matched;
        c.errors.push_back(h[j - 1]->start - r[i - 1]->start);
        c.errors.push_back(h[j - 1]->end - r[i - 1]->end);
      }
      --i, --j;
    } else if (at(i, j) == at(i - 1, j) + 1) {
      --i;
    } else {
      --j;
    }
  }
  std::reverse(c.errors.begin(), c.errors.end());
  return c;
}

}  // namespace coart
