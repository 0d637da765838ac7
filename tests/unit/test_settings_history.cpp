// Undo and redo of the viewer's settings (app/viewer_core/settings_history.h): a drag settles
// into one step, undo and redo walk the steps both ways, an unsettled change is undone first,
// a new change drops the redo steps, and the history keeps at most its size.
#include <gtest/gtest.h>

#include "app/viewer_core/settings_history.h"

namespace oc {
namespace {

UndoState with_alpha(float a) {
  UndoState s;
  s.scene.alpha = a;
  return s;
}

TEST(SettingsHistory, ADragIsOneStepAndUndoRedoWalkBothWays) {
  SettingsHistory h(0.4);
  h.observe(with_alpha(0.35f), 0.0);
  // A slider dragged through many values, then held at 0.5: one step.
  for (int i = 1; i <= 20; ++i) h.observe(with_alpha(0.35f + 0.0075f * float(i)), 0.01 * i);
  h.observe(with_alpha(0.5f), 0.3);
  h.observe(with_alpha(0.5f), 0.8);
  EXPECT_EQ(h.undo_steps(), 1u);
  // A resolution change, held: a second step.
  UndoState fine = with_alpha(0.5f);
  fine.resolution = 0.01;
  h.observe(fine, 1.0);
  h.observe(fine, 1.5);
  EXPECT_EQ(h.undo_steps(), 2u);
  std::optional<UndoState> u = h.undo(fine);
  ASSERT_TRUE(u);
  EXPECT_EQ(*u, with_alpha(0.5f));
  h.observe(*u, 1.6);  // the viewer applied it: no new step
  u = h.undo(*u);
  ASSERT_TRUE(u);
  EXPECT_EQ(*u, with_alpha(0.35f));
  EXPECT_FALSE(h.undo(*u)) << "nothing before the start";
  std::optional<UndoState> r = h.redo(*u);
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, with_alpha(0.5f));
  r = h.redo(*r);
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, fine);
  EXPECT_FALSE(h.redo(*r));
}

TEST(SettingsHistory, UnsettledChangeUndoneFirstAndNewChangesDropRedo) {
  SettingsHistory h(0.4);
  h.observe(with_alpha(0.35f), 0.0);
  h.observe(with_alpha(0.6f), 0.1);  // not settled yet
  std::optional<UndoState> u = h.undo(with_alpha(0.6f));
  ASSERT_TRUE(u);
  EXPECT_EQ(*u, with_alpha(0.35f));
  h.observe(*u, 0.2);
  EXPECT_EQ(h.redo_steps(), 1u);
  // A different change instead: the redo of 0.6 no longer applies.
  h.observe(with_alpha(0.2f), 0.3);
  EXPECT_FALSE(h.redo(with_alpha(0.2f)));
  EXPECT_EQ(h.redo_steps(), 0u);
  // Returning to the settled state cancels the pending change (no step).
  h.observe(with_alpha(0.35f), 0.4);
  h.observe(with_alpha(0.35f), 2.0);
  EXPECT_EQ(h.undo_steps(), 0u);
}

TEST(SettingsHistory, KeepsAtMostItsSize) {
  SettingsHistory h(0.0, 5);
  h.observe(with_alpha(0.0f), 0.0);
  for (int i = 1; i <= 12; ++i) {
    h.observe(with_alpha(0.05f * float(i)), double(i));
    h.observe(with_alpha(0.05f * float(i)), double(i) + 0.5);
  }
  EXPECT_EQ(h.undo_steps(), 5u);
}

}  // namespace
}  // namespace oc
