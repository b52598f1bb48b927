#include "selection.hpp"

#include "bad_samples.hpp"

namespace mitl::rogue {
namespace {

bool matches(const std::string& selector, std::string_view category) {
  if (selector.empty() || selector.size() > category.size()) return false;
  if (category.compare(0, selector.size(), selector) != 0) return false;
  return selector.size() == category.size() || category[selector.size()] == '-';
}

template <class CategoryOf>
std::vector<std::size_t> pick(const std::vector<std::string>& only, std::size_t n, CategoryOf category_of) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (selected(only, category_of(i))) out.push_back(i);
  }
  return out;
}

}  // namespace

bool selected(const std::vector<std::string>& only, Category c) {
  if (only.empty()) return true;
  for (const std::string& s : only) {
    if (matches(s, name(c))) return true;
  }
  return false;
}

std::optional<std::string> unknown_selector(const std::vector<std::string>& only) {
  for (const std::string& s : only) {
    bool any = false;
    for (std::string_view n : kCategoryNames) any = any || matches(s, n);
    if (!any) return s;
  }
  return std::nullopt;
}

Selection::Selection(const std::vector<std::string>& only)
    : decisions(pick(only, decision_variants(), decision_category)),
      observations(pick(only, observation_variants(), observation_category)),
      statuses(pick(only, status_variants(), status_category)),
      controls(pick(only, control_variants(), control_category)),
      huge(selected(only, Category::HugeFormula)) {
  for (WireKind k : {WireKind::Decision, WireKind::Observation, WireKind::Status, WireKind::Control}) {
    for (Category c : raw_categories(k)) {
      if (selected(only, c)) raw[index(k)].push_back(c);
    }
  }
}

}  // namespace mitl::rogue
