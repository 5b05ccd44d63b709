#include <gtest/gtest.h>

#include "common/diagnostics.hpp"
#include "linear/state_space.hpp"

using namespace maxq;

TEST(StateSpace, ValidateFillsDefaultNames) {
  StateSpace s = makeStateSpace(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(2, 1),
                                Eigen::MatrixXd::Ones(3, 2), Eigen::MatrixXd::Zero(3, 1), "g");
  ASSERT_EQ(s.states.size(), 2u);
  EXPECT_EQ(s.states[1].name, "x2");
  EXPECT_EQ(s.inputs[0].name, "u1");
  EXPECT_EQ(s.outputs[2].name, "y3");
}

TEST(StateSpace, BadSizeNamesMatrixAndSizes) {
  try {
    makeStateSpace(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(3, 1),
                   Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Zero(1, 1), "plant");
    FAIL() << "expected MaxqError";
  } catch (const MaxqError& e) {
    EXPECT_NE(std::string(e.what()).find("matrix B is 3x1, expected 2x1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'plant'"), std::string::npos);
  }
}
