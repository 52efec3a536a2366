#pragma once
// Tables of evaluation summaries: one row per motion category plus ALL (Fig. 7.10,
// 7.11) and the subject x model matrix of sec. 8.3 (Fig. 8.4: row = the subject whose
// sequence is tracked, column = the subject whose shape model is used). Summaries are
// pooled by frames (operator+=), so ALL is the rate over all frames, not a mean of rates.

#include <articulate/core/error.hpp>
#include <articulate/eval/sequence_evaluation.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace articulate::eval {

/// Rows keyed by category name, in the order first added; `all` pools every row.
class category_table {
 public:
  /// Pools `summary` into the row `category` (created on first use). Throws
  /// invalid_argument naming "category" for an empty name or "ALL" (reserved).
  void add(const std::string& category, const evaluation_summary& summary) {
    constexpr std::string_view where = "articulate::eval::category_table::add";
    require(!category.empty(), where, "category", "must not be empty", "\"\"");
    require(category != "ALL", where, "category", "must not be the reserved name ALL", category);
    const auto it = std::find(names_.begin(), names_.end(), category);
    if (it == names_.end()) {
      names_.push_back(category);
      rows_.push_back(summary);
    } else {
      rows_[static_cast<std::size_t>(it - names_.begin())] += summary;
    }
    all_ += summary;
  }
  [[nodiscard]] const std::vector<std::string>& categories() const noexcept { return names_; }
  [[nodiscard]] const std::vector<evaluation_summary>& rows() const noexcept { return rows_; }
  [[nodiscard]] const evaluation_summary& all() const noexcept { return all_; }
  /// The row of `category`; throws invalid_argument naming "category" if absent.
  [[nodiscard]] const evaluation_summary& row(const std::string& category) const {
    const auto it = std::find(names_.begin(), names_.end(), category);
    require(it != names_.end(), "articulate::eval::category_table::row", "category",
            "must be a category of the table", category);
    return rows_[static_cast<std::size_t>(it - names_.begin())];
  }

 private:
  std::vector<std::string> names_;
  std::vector<evaluation_summary> rows_;
  evaluation_summary all_;
};

/// Subject (rows) x model (columns) matrix of pooled summaries (Fig. 8.4). Rows and
/// columns are kept in the order first added; a cell never added has zero frames.
class subject_model_matrix {
 public:
  /// Pools `summary` into cell (subject, model). Throws invalid_argument naming
  /// "subject" or "model" for an empty name.
  void add(const std::string& subject, const std::string& model,
           const evaluation_summary& summary) {
    constexpr std::string_view where = "articulate::eval::subject_model_matrix::add";
    require(!subject.empty(), where, "subject", "must not be empty", "\"\"");
    require(!model.empty(), where, "model", "must not be empty", "\"\"");
    const std::size_t r = slot(subjects_, subject);
    const std::size_t c = slot(models_, model);
    cells_.resize(subjects_.size());
    for (auto& row : cells_) row.resize(models_.size());
    cells_[r][c] += summary;
  }
  [[nodiscard]] const std::vector<std::string>& subjects() const noexcept { return subjects_; }
  [[nodiscard]] const std::vector<std::string>& models() const noexcept { return models_; }
  /// Cell by index; throws invalid_argument naming "subject" or "model" out of range.
  [[nodiscard]] const evaluation_summary& cell(std::size_t subject, std::size_t model) const {
    constexpr std::string_view where = "articulate::eval::subject_model_matrix::cell";
    require(subject < subjects_.size(), where, "subject", "must be a row index", subject);
    require(model < models_.size(), where, "model", "must be a column index", model);
    return cells_[subject][model];
  }

 private:
  static std::size_t slot(std::vector<std::string>& names, const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end()) return static_cast<std::size_t>(it - names.begin());
    names.push_back(name);
    return names.size() - 1;
  }
  std::vector<std::string> subjects_, models_;
  std::vector<std::vector<evaluation_summary>> cells_;
};

}  // namespace articulate::eval
