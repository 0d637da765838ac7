#include "app/viewer_core/settings_history.h"

namespace oc {

void SettingsHistory::push_undo(const UndoState& s) {
  undo_.push_back(s);
  if (undo_.size() > max_) undo_.erase(undo_.begin());
}

void SettingsHistory::observe(const UndoState& now, double t) {
  if (!started_) {
    started_ = true;
    committed_ = now;
    return;
  }
  if (now == committed_) {  // back where it was (a drag returned, a build declined)
    pending_.reset();
    return;
  }
  if (!pending_ || *pending_ != now) {  // still changing
    pending_ = now;
    pending_since_ = t;
    return;
  }
  if (t - pending_since_ >= settle_) {  // held still: one step
    push_undo(committed_);
    committed_ = now;
    pending_.reset();
    redo_.clear();
  }
}

std::optional<UndoState> SettingsHistory::undo(const UndoState& now) {
  if (!started_) return std::nullopt;
  if (now != committed_) {  // a change not yet settled: undo it first
    redo_.push_back(now);
    pending_.reset();
    return committed_;
  }
  if (undo_.empty()) return std::nullopt;
  redo_.push_back(committed_);
  committed_ = undo_.back();
  undo_.pop_back();
  pending_.reset();
  return committed_;
}

std::optional<UndoState> SettingsHistory::redo(const UndoState& now) {
  if (!started_ || redo_.empty()) return std::nullopt;
  if (now != committed_) {  // a new change since the undo: it wins, the redo steps go
    redo_.clear();
    return std::nullopt;
  }
  push_undo(committed_);
  committed_ = redo_.back();
  redo_.pop_back();
  pending_.reset();
  return committed_;
}

}  // namespace oc
