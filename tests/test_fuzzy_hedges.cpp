// Octave's hedges and negation in .fis rules: every hedge on every term kind against fuzzylite 6
// (GPL, the reference only here) given the same hedges, and the Octave fuzzy-logic-toolkit's
// own tip calculator against the values Octave's evalfis gives.

#include <fl/Headers.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "faultnav/fuzzy/fis_io.hpp"
#include "faultnav/core/error.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

// fuzzylite's own "extremely" is a contrast intensifier and its consequent hedges act on the
// activation degree forwards; Octave raises μ to e in antecedents and w to 1/e in consequents.
// These hedges are Octave's, registered in fuzzylite under their own names.
template <int Tenths, bool Consequent>
class OctaveHedge : public fl::Hedge {
 public:
  static std::string hedge_name() { return std::string(Consequent ? "ocons" : "oante") + std::to_string(Tenths); }
  std::string name() const override { return hedge_name(); }
  fl::Complexity complexity() const override { return fl::Complexity().function(1); }
  fl::scalar hedge(fl::scalar x) const override {
    const double e = Tenths / 10.0;
    return std::pow(x, Consequent ? 1.0 / e : e);
  }
  OctaveHedge* clone() const override { return new OctaveHedge(*this); }
  static fl::Hedge* constructor() { return new OctaveHedge; }
};

template <int Tenths>
void register_octave_hedge() {
  fl::FactoryManager::instance()->hedge()->registerConstructor(OctaveHedge<Tenths, false>::hedge_name(),
                                                               &OctaveHedge<Tenths, false>::constructor);
  fl::FactoryManager::instance()->hedge()->registerConstructor(OctaveHedge<Tenths, true>::hedge_name(),
                                                               &OctaveHedge<Tenths, true>::constructor);
}

// A proposition in fuzzylite's words: "a is not oante30 tri".
template <typename Variable>
std::string proposition(const Variable& variable, int index, double hedge_exponent, bool consequent) {
  std::string text = variable.name + " is ";
  if (index < 0) text += "not ";
  if (hedge_exponent != hedge::none) {
    text += fmt::format("{}{} ", consequent ? "ocons" : "oante", static_cast<int>(std::lround(hedge_exponent * 10)));
  }
  return text + variable.terms[static_cast<std::size_t>(std::abs(index) - 1)].name;
}

std::string fuzzylite_rule(const SugenoSystem& s, const FuzzyRule& r) {
  std::vector<std::string> parts;
  for (std::size_t i = 0; i < s.inputs.size(); ++i) {
    if (r.antecedents[i] != 0)
      parts.push_back(proposition(s.inputs[i], r.antecedents[i], r.antecedent_hedge(i), false));
  }
  std::string text = "if ";
  for (std::size_t k = 0; k < parts.size(); ++k) text += (k ? (r.use_or ? " or " : " and ") : "") + parts[k];
  text += " then " + proposition(s.outputs[0], r.consequents[0], r.consequent_hedge(0), true);
  return text + fmt::format(" with {:.17g}", r.weight);
}

// fuzzylite reads the variables from the hedge-free .fis and the rules from text.
std::unique_ptr<fl::Engine> fuzzylite_engine(const SugenoSystem& s, const std::string& name) {
  register_octave_hedge<5>();
  register_octave_hedge<7>();
  register_octave_hedge<15>();
  register_octave_hedge<20>();
  register_octave_hedge<30>();
  register_octave_hedge<40>();
  SugenoSystem structure = s;
  structure.rules.clear();
  const auto path = std::filesystem::temp_directory_path() / ("faultnav_hedges_" + name + ".fis");
  std::ofstream(path) << format_fis(structure);
  fl::fuzzylite::setMachEps(1e-300);
  std::unique_ptr<fl::Engine> engine(fl::FisImporter().fromFile(path.string()));
  fl::RuleBlock* block = engine->getRuleBlock(0);
  for (const auto& rule : s.rules) block->addRule(fl::Rule::parse(fuzzylite_rule(s, rule), engine.get()));
  return engine;
}

constexpr std::array<double, 7> kHedges{hedge::none,      hedge::somewhat, 0.7, 1.5, hedge::very,
                                        hedge::extremely, hedge::very_very};

// Every term of every input under `h`, plain and negated, alone and in AND/OR pairs; the
// consequents under the hedges in turn, plain and negated.
SugenoSystem hedged_system(double h) {
  SugenoSystem s = load_fis(test::source_path("tests/data/all_terms.fis"));
  s.outputs.resize(1);
  s.rules.clear();
  const auto add = [&](std::vector<int> antecedents, bool use_or) {
    FuzzyRule r;
    const std::size_t k = s.rules.size();
    r.antecedents = std::move(antecedents);
    r.antecedent_hedges.assign(s.inputs.size(), h);
    const int consequent = static_cast<int>(k % s.outputs[0].terms.size()) + 1;
    r.consequents = {(k / 3) % 2 == 1 ? -consequent : consequent};
    r.consequent_hedges = {kHedges[k % kHedges.size()]};
    r.weight = k % 4 == 3 ? 0.6 : 1.0;
    r.use_or = use_or;
    s.rules.push_back(r);
  };
  for (std::size_t i = 0; i < s.inputs.size(); ++i) {
    for (int t = 1; t <= static_cast<int>(s.inputs[i].terms.size()); ++t) {
      for (const int sign : {1, -1}) {
        std::vector<int> a(s.inputs.size(), 0);
        a[i] = sign * t;
        add(a, false);
        a[(i + 1) % s.inputs.size()] = -sign * (t % 3 + 1);
        add(a, false);
        add(a, true);
      }
    }
  }
  return s;
}

TEST(SugenoHedges, EveryHedgeOnEveryTermMatchesFuzzylite) {
  for (const double h : kHedges) {
    SCOPED_TRACE(fmt::format("antecedent hedge {}", h));
    const auto system = parse_fis(format_fis(hedged_system(h)), "hedged.fis");
    const SugenoEngine engine(system);
    EXPECT_LT(engine.indexed_rule_count(), system.rules.size());  // hedged or negated rules are scanned
    auto reference = fuzzylite_engine(system, fmt::format("{}", h));
    test::Random rnd;
    int compared = 0;
    for (int k = 0; k < test::case_count(5000); ++k) {
      std::vector<double> x;
      for (std::size_t i = 0; i < system.inputs.size(); ++i) {
        x.push_back(rnd.uniform(system.inputs[i].range_min, system.inputs[i].range_max));
        reference->getInputVariable(i)->setValue(x.back());
      }
      reference->process();
      const double want = reference->getOutputVariable(0)->getValue();
      if (std::isnan(want)) continue;  // no rule fired: fuzzylite gives NaN, MATLAB mid-range
      ASSERT_NEAR(engine.evaluate(x), want, 1e-12 * std::max(1.0, std::abs(want))) << "case " << k;
      ++compared;
    }
    EXPECT_GT(compared, test::case_count(5000) / 2);
  }
}

TEST(SugenoHedges, OctaveEncodingReadsAndWritesBack) {
  const std::string rules = "1.05 -2.2 0.3, 1.3 (1) : 1\n-1.4 1.15 2, -2 (0.5) : 2\n";
  SugenoSystem s = hedged_system(hedge::none);
  s.rules.clear();
  std::string text = format_fis(s);
  text.replace(text.find("NumRules=0"), 10, "NumRules=2");
  text += rules;
  const SugenoSystem read = parse_fis(text, "octave.fis");
  ASSERT_EQ(read.rules.size(), 2U);
  EXPECT_EQ(read.rules[0].antecedents, (std::vector<int>{1, -2, 0}));
  EXPECT_EQ(read.rules[0].antecedent_hedges, (std::vector<double>{0.5, 2.0, 0.0}));  // a hedge on 0 is ignored
  EXPECT_EQ(read.rules[0].consequent_hedges, (std::vector<double>{3.0}));
  EXPECT_EQ(read.rules[1].antecedents, (std::vector<int>{-1, 1, 2}));
  EXPECT_EQ(read.rules[1].antecedent_hedges, (std::vector<double>{4.0, 1.5, 0.0}));
  EXPECT_EQ(read.rules[1].consequents, (std::vector<int>{-2}));
  EXPECT_TRUE(read.rules[1].consequent_hedges.empty());
  const std::string written = format_fis(read);
  EXPECT_NE(written.find("1.05 -2.20 0, 1.30 (1) : 1"), std::string::npos) << written;
  EXPECT_NE(written.find("-1.40 1.15 2, -2 (0.5) : 2"), std::string::npos) << written;
  const SugenoSystem again = parse_fis(written, "written.fis");
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(again.rules[r].antecedents, read.rules[r].antecedents);
    EXPECT_EQ(again.rules[r].antecedent_hedges, read.rules[r].antecedent_hedges);
    EXPECT_EQ(again.rules[r].consequents, read.rules[r].consequents);
  }
}

TEST(SugenoHedges, UnwritableHedgesAreRefused) {
  SugenoSystem s = hedged_system(hedge::very);
  s.rules[0].antecedent_hedges[0] = 0.25;  // not a multiple of 0.1: Octave's encoding cannot hold it
  EXPECT_THROW(validate(s, "test"), Error);
  s.rules[0].antecedent_hedges[0] = 10.0;
  EXPECT_THROW(validate(s, "test"), Error);
  s.rules[0].antecedent_hedges.pop_back();
  EXPECT_THROW(validate(s, "test"), Error);
  // "1.999": the fraction rounds to a whole term, which names another term.
  std::string text = format_fis(hedged_system(hedge::none));
  const auto rules_at = text.find("[Rules]\n") + 8;
  text.replace(rules_at, text.find(',', rules_at) - rules_at, "1.999 0 0");
  try {
    (void)parse_fis(text, "bad.fis");
    FAIL() << "accepted 1.999";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("antecedent index '1.999'"), std::string::npos) << e.what();
  }
}

// tests/data/octave/: the toolkit's sugeno_tip_calculator.fis as it ships (einstein_product,
// every built-in hedge in antecedents and consequents, three outputs), and evalfis's outputs
// on a 0.25 grid from tests/octave/evalfis_grid.m.
TEST(SugenoHedges, OctaveTipCalculatorEvaluatesLikeEvalfis) {
  const SugenoEngine engine(load_fis(test::source_path("tests/data/octave/sugeno_tip_calculator.fis")));
  std::ifstream golden(test::source_path("tests/data/octave/sugeno_tip_calculator.evalfis.txt"));
  std::string line;
  int rows = 0;
  while (std::getline(golden, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::array<double, 2> x{};
    std::array<double, 3> want{}, got{};
    in >> x[0] >> x[1] >> want[0] >> want[1] >> want[2];
    engine.evaluate(x, got);
    for (std::size_t o = 0; o < 3; ++o) ASSERT_NEAR(got[o], want[o], 1e-12) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 37 * 37);
}

}  // namespace
}  // namespace faultnav
