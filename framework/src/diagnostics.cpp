#include "diagnostics.hpp"

#include <algorithm>
#include <sstream>

namespace canopy::detail {

std::string SourceLocation::str() const {
  std::ostringstream out;
  out << (file.empty() ? "<unknown>" : file);
  if (line > 0) out << ':' << line;
  if (line > 0 && column > 0) out << ':' << column;
  return out.str();
}

void Diagnostics::error(SourceLocation where, std::string message, std::string hint) {
  errors_.push_back({std::move(where), std::move(message), std::move(hint)});
}

void Diagnostics::append(const Diagnostics& other) {
  errors_.insert(errors_.end(), other.errors_.begin(), other.errors_.end());
}

std::string Diagnostics::format() const {
  std::ostringstream out;
  for (const auto& e : errors_) {
    out << e.where.str() << ": error: " << e.message << '\n';
    if (!e.hint.empty()) out << "    " << e.hint << '\n';
  }
  return out.str();
}

ValidationError::ValidationError(Diagnostics diagnostics)
    : std::runtime_error(diagnostics.format()), diagnostics_(std::move(diagnostics)) {}

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::vector<std::string> nearest_first(std::string_view wanted, std::vector<std::string> candidates) {
  std::stable_sort(candidates.begin(), candidates.end(), [&](const auto& x, const auto& y) {
    return edit_distance(wanted, x) < edit_distance(wanted, y);
  });
  return candidates;
}

std::string join_candidates(std::string_view wanted, std::vector<std::string> candidates) {
  if (candidates.empty()) return "(none)";
  if (!wanted.empty()) candidates = nearest_first(wanted, std::move(candidates));
  std::string out;
  for (const auto& c : candidates) out += (out.empty() ? "" : ", ") + c;
  return out;
}

}  // namespace canopy::detail
