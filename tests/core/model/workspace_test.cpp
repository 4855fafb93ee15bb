// Workspace sizing: every field is sized from the model at construction.
#include <gtest/gtest.h>

#include "stiffrt/core/model/workspace.hpp"

TEST(Workspace, SizesFollowTheModel) {
  stiffrt::core::RobotModel model;
  model.joints.resize(3);
  model.links.resize(3);
  model.task = stiffrt::core::TaskSpace::kPose6D;
  stiffrt::core::Workspace ws(model);
  EXPECT_EQ(ws.J.rows(), 6);
  EXPECT_EQ(ws.J.cols(), 3);
  EXPECT_EQ(ws.M.rows(), 3);
  EXPECT_EQ(ws.x.size(), 3);
}
