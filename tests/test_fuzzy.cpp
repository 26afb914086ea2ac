// The Sugeno engine and the .fis reader against fuzzylite 6 (GPL, used only here as the
// reference implementation).

#include <fl/Headers.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <limits>
#include <memory>

#include "faultnav/fuzzy/fis_io.hpp"
#include "faultnav/core/error.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

// fuzzylite's HamacherSum computes (a + b − 2ab) / (1 − ab), which cancels catastrophically
// near 1 (three OR terms, two at 1, give degrees of 2 or 0.5): the reference uses the same
// S-norm as its dual, 1 − HamacherProduct(1 − a, 1 − b), exact there.
class DualHamacherSum : public fl::SNorm {
 public:
  std::string className() const override { return "DualHamacherSum"; }
  fl::Complexity complexity() const override { return fl::Complexity().arithmetic(8); }
  fl::scalar compute(fl::scalar a, fl::scalar b) const override {
    return 1.0 - fl::HamacherProduct().compute(1.0 - a, 1.0 - b);
  }
  fl::SNorm* clone() const override { return new DualHamacherSum(*this); }
};

struct Reference {
  std::unique_ptr<fl::Engine> engine;
  explicit Reference(const std::string& path) {
    fl::fuzzylite::setMachEps(1e-300);  // exact comparisons, as the engine makes them
    engine.reset(fl::FisImporter().fromFile(path));
    for (std::size_t b = 0; b < engine->numberOfRuleBlocks(); ++b) {
      fl::RuleBlock* block = engine->getRuleBlock(b);
      if (block->getDisjunction() != nullptr && block->getDisjunction()->className() == "HamacherSum") {
        block->setDisjunction(new DualHamacherSum);
      }
    }
  }
  std::vector<double> evaluate(const std::vector<double>& x) {
    for (std::size_t i = 0; i < x.size(); ++i) engine->getInputVariable(i)->setValue(x[i]);
    engine->process();
    std::vector<double> y;
    for (std::size_t o = 0; o < engine->numberOfOutputVariables(); ++o)
      y.push_back(engine->getOutputVariable(o)->getValue());
    return y;
  }
};

void compare_with_fuzzylite(const std::string& path, int cases) {
  const std::string& relative = path;
  const SugenoEngine engine(load_fis(path));
  Reference reference(path);
  test::Random rnd;
  const auto& inputs = engine.system().inputs;
  std::vector<double> x(inputs.size());
  std::vector<double> y(engine.system().outputs.size());
  int compared = 0;
  for (int k = 0; k < cases; ++k) {
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = rnd.uniform(inputs[i].range_min, inputs[i].range_max);
    engine.evaluate(x, y);
    const auto want = reference.evaluate(x);
    for (std::size_t o = 0; o < y.size(); ++o) {
      if (std::isnan(want[o])) continue;  // no rule fired: fuzzylite gives NaN, MATLAB mid-range
      ASSERT_NEAR(y[o], want[o], 1e-12) << relative << " case " << k;
      ++compared;
    }
  }
  EXPECT_GT(compared, cases / 2);
}

TEST(Sugeno, RunToGoalMatchesFuzzylite) {
  compare_with_fuzzylite(test::source_path("planner/rules/run_to_goal.fis"), test::case_count(100000));
}
TEST(Sugeno, ObstacleAvoidanceMatchesFuzzylite) {
  compare_with_fuzzylite(test::source_path("planner/rules/obstacle_avoidance.fis"), test::case_count(100000));
}
TEST(Sugeno, EveryTermKindAndOperatorMatchesFuzzylite) {
  compare_with_fuzzylite(test::source_path("tests/data/all_terms.fis"), test::case_count(100000));
}

TEST(Sugeno, ProductAndProborVariantsMatchFuzzylite) {
  auto system = load_fis(test::source_path("tests/data/all_terms.fis"));
  system.and_method = AndMethod::prod;
  system.or_method = OrMethod::probor;
  system.defuzz_method = DefuzzMethod::wtsum;
  const auto path = std::filesystem::temp_directory_path() / "faultnav_prod_probor.fis";
  std::ofstream(path) << format_fis(system);
  compare_with_fuzzylite(path.string(), test::case_count(20000));
}

std::filesystem::path write_temp_fis(const SugenoSystem& system, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("faultnav_" + name + ".fis");
  std::ofstream(path) << format_fis(system);
  return path;
}

// A tuple of one plain rule (weight 1, constant consequents) is fired from its constants, the
// others rule by rule: with two outputs, a tuple filed twice, weights below 1, linear and missing
// consequents beside them, both against fuzzylite.
TEST(Sugeno, OneRuleConstantTuplesAndTheGeneralPathMatchFuzzylite) {
  auto system = load_fis(test::source_path("tests/data/all_terms.fis"));
  FuzzyRule plain = system.rules.front();
  plain.weight = 1.0;
  plain.antecedents = {2, 3, 1};
  plain.consequents = {1, 1};
  system.rules.push_back(plain);
  plain.antecedents = {4, 1, 3};
  plain.consequents = {3, 1};
  system.rules.push_back(plain);
  plain.antecedents = {3, 3, 3};
  system.rules.push_back(plain);
  plain.consequents = {1, 1};  // the same tuple again
  system.rules.push_back(plain);
  compare_with_fuzzylite(write_temp_fis(system, "constant_tuples").string(), test::case_count(20000));
}

// The Octave fuzzy-logic-toolkit's T-norms and S-norms, every pair, against fuzzylite's (which
// reads the same names from a .fis): AND rules (indexed) and OR/NOT rules (scanned) alike.
TEST(Sugeno, OctaveTNormsAndSNormsMatchFuzzylite) {
  const std::vector<std::pair<AndMethod, OrMethod>> pairs{{AndMethod::einstein_product, OrMethod::einstein_sum},
                                                          {AndMethod::hamacher_product, OrMethod::hamacher_sum},
                                                          {AndMethod::bounded_difference, OrMethod::bounded_sum},
                                                          {AndMethod::drastic_product, OrMethod::drastic_sum},
                                                          {AndMethod::einstein_product, OrMethod::bounded_sum}};
  for (const auto& [and_method, or_method] : pairs) {
    auto system = load_fis(test::source_path("tests/data/all_terms.fis"));
    system.and_method = and_method;
    system.or_method = or_method;
    const auto path = write_temp_fis(system, std::string(to_string(and_method)));
    SCOPED_TRACE(std::string(to_string(and_method)) + " / " + std::string(to_string(or_method)));
    EXPECT_EQ(load_fis(path).and_method, and_method);  // the name round-trips
    compare_with_fuzzylite(path.string(), test::case_count(20000));
  }
}

// algebraic_product / algebraic_sum are MATLAB's prod / probor under the toolkit's names:
// fuzzylite, which knows only the MATLAB names, evaluates the prod/probor file.
TEST(Sugeno, AlgebraicProductAndSumAreProdAndProbor) {
  auto system = load_fis(test::source_path("tests/data/all_terms.fis"));
  system.and_method = AndMethod::prod;
  system.or_method = OrMethod::probor;
  const auto matlab = write_temp_fis(system, "prod_probor_names");
  system.and_method = AndMethod::algebraic_product;
  system.or_method = OrMethod::algebraic_sum;
  const SugenoEngine octave(load_fis(write_temp_fis(system, "algebraic_names")));
  Reference reference(matlab.string());
  test::Random rnd;
  std::vector<double> x(3), y(2);
  for (int k = 0; k < test::case_count(5000); ++k) {
    for (std::size_t i = 0; i < 3; ++i) x[i] = rnd.uniform(system.inputs[i].range_min, system.inputs[i].range_max);
    octave.evaluate(x, y);
    const auto want = reference.evaluate(x);
    for (std::size_t o = 0; o < 2; ++o) {
      if (!std::isnan(want[o])) {
        ASSERT_NEAR(y[o], want[o], 1e-12) << "case " << k;
      }
    }
  }
}

// fuzzylite's exports write Ramp terms as rampmf; an input with NumMFs=0 (MATLAB allows it)
// only feeds the linear outputs. Both as fuzzylite evaluates them.
TEST(Sugeno, RampTermsAndInputsWithoutTermsMatchFuzzylite) {
  const std::string text = R"([System]
Name='ramps'
Type='sugeno'
Version=2.0
NumInputs=3
NumOutputs=1
NumRules=4
AndMethod='prod'
OrMethod='max'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='wtaver'

[Input1]
Name='x'
Range=[0 10]
NumMFs=2
MF1='rising':'rampmf',[2 8]
MF2='falling':'rampmf',[6 1]

[Input2]
Name='load'
Range=[-1 1]
NumMFs=0

[Input3]
Name='y'
Range=[0 1]
NumMFs=2
MF1='low':'trimf',[-1 0 1]
MF2='high':'rampmf',[0.2 0.9]

[Output1]
Name='u'
Range=[-10 10]
NumMFs=2
MF1='lin':'linear',[0.5 2 -1 0.25]
MF2='c':'constant',[-2]

[Rules]
1 0 1, 1 (1) : 1
2 0 2, 2 (1) : 1
1 0 2, 2 (0.5) : 1
2 0 0, 1 (1) : 2
)";
  const auto path = std::filesystem::temp_directory_path() / "faultnav_ramps.fis";
  std::ofstream(path) << text;
  const SugenoSystem system = load_fis(path);
  EXPECT_EQ(system.inputs[0].terms[0].kind, MembershipKind::rampmf);
  EXPECT_TRUE(system.inputs[1].terms.empty());
  EXPECT_DOUBLE_EQ(system.inputs[0].terms[1](3.5), 0.5);  // falling: (6 − 3.5) / (6 − 1)
  compare_with_fuzzylite(path.string(), test::case_count(20000));
  // A rule may not name a term of the input that has none.
  std::string bad = text;
  bad.replace(bad.find("1 0 1, 1 (1) : 1"), 16, "1 1 1, 1 (1) : 1");
  std::ofstream(path) << bad;
  EXPECT_THROW((void)load_fis(path), Error);
}

TEST(Fis, UnknownMethodsAndBadRampsNameTheLine) {
  const auto system = load_fis(test::source_path("tests/data/all_terms.fis"));
  std::string text = format_fis(system);
  const auto path = std::filesystem::temp_directory_path() / "faultnav_bad_method.fis";
  std::string bad_and = text;
  bad_and.replace(bad_and.find("AndMethod='min'"), 15, "AndMethod='yager'");
  std::ofstream(path) << bad_and;
  try {
    (void)load_fis(path);
    FAIL() << "an unknown AndMethod loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("AndMethod 'yager'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(":8:"), std::string::npos) << e.what();
  }
  std::string bad_ramp = text;
  bad_ramp.replace(bad_ramp.find("'trimf',[-5 -2 1]"), 17, "'rampmf',[2 2]");
  std::ofstream(path) << bad_ramp;
  EXPECT_THROW((void)load_fis(path), Error);
}

// The index weighs exactly the rules whose every term has a non-zero degree (counted here by
// brute force over all 324), a handful per call, and still gives the full scan's answer.
TEST(Sugeno, OnlyTheFiringRulesAreVisited) {
  const SugenoSystem system = load_fis(test::source_path("planner/rules/obstacle_avoidance.fis"));
  const SugenoEngine engine(system);
  ASSERT_EQ(engine.indexed_rule_count(), 324U);
  const auto degree = [&](std::size_t input, int term, double x) {
    const MembershipFunction& f = system.inputs[input].terms[static_cast<std::size_t>(term - 1)];
    const double clamped = std::clamp(x, system.inputs[input].range_min, system.inputs[input].range_max);
    return evaluate_membership(f.kind, f.params.data(), clamped);
  };
  std::size_t most = 0;
  for (const std::array<double, 3> x : {std::array<double, 3>{0.1, 0.4, -0.3},
                                        {-2.5, 1.1, 2.0},
                                        {3.0, 0.05, -3.0},
                                        {0.0, 1.5, 0.0},
                                        {1.234, 0.777, 2.5}}) {
    std::size_t firing = 0;
    for (const FuzzyRule& rule : system.rules) {
      bool all = true;
      for (std::size_t i = 0; i < 3; ++i)
        all = all && (rule.antecedents[i] == 0 || degree(i, rule.antecedents[i], x[i]) > 0.0);
      firing += all ? 1 : 0;
    }
    double out = 0.0;
    const std::size_t weighed = engine.evaluate_counting_rules(x, span<double>(&out, 1));
    EXPECT_EQ(weighed, firing) << x[0] << ", " << x[1] << ", " << x[2];
    EXPECT_GT(weighed, 0U);
    most = std::max(most, weighed);
  }
  EXPECT_LE(most, 8U);  // at most two overlapping terms per input
}

TEST(Sugeno, NoFiringRuleGivesMidRangeAsMatlab) {
  // One rule on a = low [0, 1, 2]; at a = 5 nothing fires → the middle of y's range [2, 8].
  const auto text = R"([System]
Name='gap'
Type='sugeno'
NumInputs=1
NumOutputs=1
NumRules=1
AndMethod='prod'
OrMethod='max'
DefuzzMethod='wtaver'
[Input1]
Name='a'
Range=[0 10]
NumMFs=1
MF1='low':'trimf',[0 1 2]
[Output1]
Name='y'
Range=[2 8]
NumMFs=1
MF1='k':'constant',[3]
[Rules]
1, 1 (1) : 1
)";
  const SugenoEngine engine(parse_fis(text, "gap.fis"));
  EXPECT_DOUBLE_EQ(engine.evaluate(std::vector<double>{1.0}), 3.0);
  EXPECT_DOUBLE_EQ(engine.evaluate(std::vector<double>{5.0}), 5.0);   // no rule fires
  EXPECT_DOUBLE_EQ(engine.evaluate(std::vector<double>{-4.0}), 5.0);  // saturated to 0, where μ = 0
  EXPECT_DOUBLE_EQ(engine.evaluate(std::vector<double>{1.5}), 3.0);
}

TEST(Fis, RoundTripIsExact) {
  for (const char* f :
       {"planner/rules/run_to_goal.fis", "planner/rules/obstacle_avoidance.fis", "tests/data/all_terms.fis"}) {
    const auto a = load_fis(test::source_path(f));
    const auto text = format_fis(a);
    const auto b = parse_fis(text, "round trip");
    EXPECT_EQ(format_fis(b), text) << f;
    ASSERT_EQ(a.rules.size(), b.rules.size());
    for (std::size_t r = 0; r < a.rules.size(); ++r) {
      EXPECT_EQ(a.rules[r].antecedents, b.rules[r].antecedents);
      EXPECT_EQ(a.rules[r].weight, b.rules[r].weight);
    }
    EXPECT_EQ(a.inputs[0].terms[0].params, b.inputs[0].terms[0].params);
  }
}

std::string fis_error(const std::string& text) {
  try {
    (void)parse_fis(text, "bad.fis");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Fis, MalformedFilesNameTheLine) {
  const std::string good = R"([System]
Name='x'
Type='sugeno'
NumInputs=1
NumOutputs=1
NumRules=1
[Input1]
Name='a'
Range=[0 1]
NumMFs=1
MF1='t':'trimf',[0 0.5 1]
[Output1]
Name='y'
Range=[0 1]
NumMFs=1
MF1='k':'constant',[1]
[Rules]
1, 1 (1) : 1
)";
  EXPECT_EQ(fis_error(good), "");
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    return fis_error(s);
  };
  EXPECT_NE(replace("Type='sugeno'", "Type='mamdani'").find("bad.fis:3"), std::string::npos);
  EXPECT_NE(replace("'trimf'", "'foomf'").find("unknown membership function 'foomf'"), std::string::npos);
  EXPECT_NE(replace("[0 0.5 1]", "[0 0.5]").find("needs 3 parameters"), std::string::npos);
  EXPECT_NE(replace("[0 0.5 1]", "[1 0.5 0]").find("not ordered"), std::string::npos);
  EXPECT_NE(replace("Range=[0 1]", "Range=[1 0]").find("Range"), std::string::npos);
  EXPECT_NE(replace("1, 1 (1) : 1", "2, 1 (1) : 1").find("rule 1"), std::string::npos);
  EXPECT_NE(replace("1, 1 (1) : 1", "1 1 (1) : 1").find("bad.fis:18"), std::string::npos);
  EXPECT_NE(replace("NumRules=1", "NumRules=2").find("NumRules=2"), std::string::npos);
  EXPECT_NE(replace("[0 0.5 1]", "[0 nan 1]").find("finite"), std::string::npos);
  EXPECT_NE(replace("[Input1]", "[Inputs]").find("[Input1]"), std::string::npos);
  EXPECT_NE(replace("NumRules=1", "NumRules=1\nAndMethod='avg'").find("AndMethod 'avg'"), std::string::npos);
}

TEST(Fis, FuzzRegressionHugeRuleIndex) {
  // From fuzz/fuzz_fis: a rule index beyond the range of int.
  EXPECT_THROW((void)load_fis(test::source_path("tests/data/fuzz_fis_crash_1.fis")), Error);
  SugenoSystem s = load_fis(test::source_path("planner/rules/run_to_goal.fis"));
  s.rules[0].antecedents[0] = std::numeric_limits<int>::min();
  EXPECT_THROW(validate(s, "test"), Error);
}

}  // namespace
}  // namespace faultnav
