#include <gtest/gtest.h>

#include <set>

#include "faultnav/core/error.hpp"
#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/mecanum_dynamics.hpp"

namespace faultnav {
namespace {

TEST(FaultSet, ParseAndPrint) {
  EXPECT_EQ(FaultSet::parse("none").mask(), 0);
  EXPECT_EQ(FaultSet::parse("24").wheels(), (std::vector<int>{2, 4}));
  EXPECT_EQ(FaultSet::parse("4,2").to_string(), "24");
  EXPECT_EQ(FaultSet{}.to_string(), "none");
  EXPECT_THROW((void)FaultSet::parse("5"), Error);
  EXPECT_THROW((void)FaultSet::parse("22"), Error);
  EXPECT_THROW((void)FaultSet::parse("x"), Error);
  try {
    (void)FaultSet::parse("15", "--faults");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--faults"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("wheel 5"), std::string::npos);
  }
}

TEST(FaultSet, PaperStatesOfAllSixteenSets) {
  const auto state = [](const char* s) { return classify(FaultSet::parse(s)); };
  EXPECT_EQ(state("none"), PaperState::S1);
  for (const char* s : {"1", "2", "3", "4"}) EXPECT_EQ(state(s), PaperState::S2) << s;
  EXPECT_EQ(state("12"), PaperState::S3);
  EXPECT_EQ(state("34"), PaperState::S3);
  EXPECT_EQ(state("23"), PaperState::S4);
  EXPECT_EQ(state("14"), PaperState::S4);
  EXPECT_EQ(state("13"), PaperState::S5);
  EXPECT_EQ(state("24"), PaperState::S5);
  for (const char* s : {"123", "124", "134", "234", "1234"}) EXPECT_EQ(state(s), PaperState::S6) << s;
}

TEST(FaultSet, ControllabilityIsDerivedFromTheModel) {
  const MecanumModel model{RobotParameters{}};
  int controllable = 0;
  for (const auto set : all_fault_sets()) {
    const auto a = analyze(model, set);
    const int healthy = 4 - set.count();
    EXPECT_EQ(a.force_rank, std::min(healthy, 3)) << set.to_string();
    EXPECT_EQ(a.controllable, a.state != PaperState::S6) << set.to_string();
    EXPECT_EQ(a.fully_actuated, healthy >= 3) << set.to_string();
    if (a.controllable) ++controllable;
    if (healthy == 2) {
      EXPECT_EQ(a.lie_closure_rank, 3) << "the bracket with rotation adds the third direction";
    }
  }
  EXPECT_EQ(controllable, 11);  // the paper's n = 11 cases
}

TEST(FaultSet, CommandableMotionsOfUnderActuatedSets) {
  const MecanumModel model{RobotParameters{}};
  // Diagonal fault {2,4}: wheels 1 and 3 push along the body diagonal v_x = v_y, and spin.
  const auto diagonal = analyze(model, FaultSet::parse("24"));
  EXPECT_TRUE(diagonal.can_translate_diagonal_pos);
  EXPECT_TRUE(diagonal.can_rotate_in_place);
  EXPECT_FALSE(diagonal.can_translate_x);
  EXPECT_FALSE(diagonal.can_translate_y);
  const auto other_diagonal = analyze(model, FaultSet::parse("13"));
  EXPECT_TRUE(other_diagonal.can_translate_diagonal_neg);
  // Rear pair {3,4} failed: wheels 1 and 2 give pure v_y but v_x only coupled with rotation.
  const auto rear = analyze(model, FaultSet::parse("34"));
  EXPECT_TRUE(rear.can_translate_y);
  EXPECT_FALSE(rear.can_translate_x);
  EXPECT_FALSE(rear.can_rotate_in_place);
  // Right pair {2,3} failed: wheels 1 and 4 give pure v_x, v_y coupled with rotation.
  const auto right = analyze(model, FaultSet::parse("23"));
  EXPECT_TRUE(right.can_translate_x);
  EXPECT_FALSE(right.can_translate_y);
  EXPECT_EQ(right.commandable_twists.cols(), 2);
  // One healthy wheel: one coupled direction only.
  const auto single = analyze(model, FaultSet::parse("234"));
  EXPECT_EQ(single.lie_closure_rank, 1);
  EXPECT_EQ(analyze(model, FaultSet::parse("1234")).motions_text(), "none");
}

}  // namespace
}  // namespace faultnav
