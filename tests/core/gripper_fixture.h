#pragma once
// The small parallel-jaw gripper the planner and suitable-pair tests share: fingers 30 long,
// 6 wide and 3 thick, a palm 10 deep and 6 wide, pads 6 long (millimetres), opening from 0 to
// `max_opening`.
#include "core/gripper.h"

namespace dg::test {

inline GripperParams testGripper(double max_opening) {
  GripperParams g;
  g.name = "test";
  g.max_opening = max_opening;
  g.min_opening = 0;
  g.finger_length = 30;
  g.finger_width = 6;
  g.finger_thickness = 3;
  g.palm_depth = 10;
  g.palm_width = 6;
  g.pad_length = 6;
  return g;
}

}  // namespace dg::test
