#include "faultnav/fuzzy/fis_io.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "faultnav/core/error.hpp"
#include "faultnav/core/text_input.hpp"

namespace faultnav {
namespace {

std::string trim(std::string_view s) {
  std::size_t a = 0;
  std::size_t b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

struct Line {
  std::string text;
  int number = 0;
};

struct Section {
  std::string name;
  int line = 0;
  std::vector<std::pair<std::string, Line>> entries;  // key → value (in order)
  std::vector<Line> raw;                              // for [Rules]
};

class FisParser {
 public:
  FisParser(std::string_view text, std::string_view source) : source_(source) {
    std::istringstream in{std::string(text)};
    std::string line;
    int number = 0;
    Section* current = nullptr;
    while (std::getline(in, line)) {
      ++number;
      const std::string t = trim(line);
      if (t.empty() || t[0] == '%' || t[0] == '#') continue;
      if (t.front() == '[' && t.back() == ']') {
        sections_.push_back({t.substr(1, t.size() - 2), number, {}, {}});
        current = &sections_.back();
        continue;
      }
      if (current == nullptr) fail(number, fmt::format("'{}' comes before any [Section]", t));
      if (current->name == "Rules") {
        current->raw.push_back({t, number});
        continue;
      }
      const auto eq = t.find('=');
      if (eq == std::string::npos) fail(number, fmt::format("expected key=value, got '{}'", t));
      current->entries.emplace_back(trim(std::string_view(t).substr(0, eq)),
                                    Line{trim(std::string_view(t).substr(eq + 1)), number});
    }
  }

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw Error(fmt::format("{}:{}: {}", source_, line, what));
  }

  const Section& section(const std::string& name) const {
    for (const auto& s : sections_) {
      if (s.name == name) return s;
    }
    throw Error(fmt::format("{}: missing section [{}]", source_, name));
  }

  const Line* find(const Section& s, const std::string& key) const {
    for (const auto& [k, v] : s.entries) {
      if (k == key) return &v;
    }
    return nullptr;
  }

  const Line& get(const Section& s, const std::string& key) const {
    if (const Line* v = find(s, key)) return *v;
    throw Error(fmt::format("{}:{}: [{}] has no {}", source_, s.line, s.name, key));
  }

  std::string quoted(const Line& v, const std::string& key) const {
    const std::string& t = v.text;
    if (t.size() < 2 || t.front() != '\'' || t.back() != '\'')
      fail(v.number, fmt::format("{} must be a quoted string", key));
    return t.substr(1, t.size() - 2);
  }

  double number(const std::string& text, int line, const std::string& key) const {
    const auto v = parse_finite_number(text);
    if (!v) fail(line, fmt::format("{}: '{}' is not a finite number", key, text));
    return *v;
  }

  int integer(const Line& v, const std::string& key) const {
    const double d = number(v.text, v.number, key);
    if (d != std::floor(d) || d < 0 || d > 1e6) fail(v.number, fmt::format("{} must be a non-negative integer", key));
    return static_cast<int>(d);
  }

  std::vector<double> vector(const std::string& text, int line, const std::string& key) const {
    const std::string t = trim(text);
    if (t.size() < 2 || t.front() != '[' || t.back() != ']') fail(line, fmt::format("{} must be [numbers]", key));
    std::vector<double> out;
    std::istringstream in(t.substr(1, t.size() - 2));
    std::string item;
    while (in >> item) {
      // MATLAB separates by spaces; tolerate commas.
      std::size_t start = 0;
      while (start <= item.size()) {
        const std::size_t comma = item.find(',', start);
        const std::string piece = item.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (!piece.empty()) out.push_back(number(piece, line, key));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    }
    return out;
  }

  std::string_view source() const { return source_; }

 private:
  std::string source_;
  std::vector<Section> sections_;
};

// MF1='name':'type',[params]
struct MfLine {
  std::string name;
  std::string type;
  std::vector<double> params;
};

MfLine parse_mf(const FisParser& p, const Line& v, const std::string& key) {
  const std::string& t = v.text;
  const auto q1 = t.find('\'');
  const auto q2 = t.find('\'', q1 + 1);
  const auto q3 = t.find('\'', q2 + 1);
  const auto q4 = t.find('\'', q3 + 1);
  const auto colon = t.find(':', q2 == std::string::npos ? 0 : q2);
  const auto comma = t.find(',', q4 == std::string::npos ? 0 : q4);
  if (q1 != 0 || q4 == std::string::npos || colon == std::string::npos || colon > q3 || comma == std::string::npos) {
    p.fail(v.number, fmt::format("{} must look like 'name':'type',[parameters]", key));
  }
  return {t.substr(q1 + 1, q2 - q1 - 1), t.substr(q3 + 1, q4 - q3 - 1), p.vector(t.substr(comma + 1), v.number, key)};
}

template <typename Range>
void read_range(const FisParser& p, const Section& s, Range& out_min, Range& out_max) {
  const Line& r = p.get(s, "Range");
  const auto v = p.vector(r.text, r.number, "Range");
  if (v.size() != 2) p.fail(r.number, "Range must be [min max]");
  out_min = v[0];
  out_max = v[1];
}

void read_methods(const FisParser& p, const Section& sys, SugenoSystem& s) {
  const auto method = [&](const char* key, const char* fallback) {
    const Line* v = p.find(sys, key);
    return std::pair<std::string, int>{v ? p.quoted(*v, key) : fallback, v ? v->number : sys.line};
  };
  // A method with two spellings: true for the first, false for the second, else an error.
  const auto either = [&](const char* key, const char* first, const char* second, const char* fallback) {
    const auto [value, line] = method(key, fallback);
    if (value != first && value != second)
      p.fail(line, fmt::format("{} '{}' is not {} or {}", key, value, first, second));
    return value == first;
  };
  // AND and OR: one of the named methods, else an error listing them.
  const auto named = [&](const char* key, const char* fallback, auto parse, const char* choices) {
    const auto [name, line] = method(key, fallback);
    const auto parsed = parse(name);
    if (!parsed) p.fail(line, fmt::format("{} '{}' is not {}", key, name, choices));
    return *parsed;
  };
  s.and_method = named("AndMethod", "prod", parse_and_method,
                       "min, prod, algebraic_product, einstein_product, hamacher_product, bounded_difference or "
                       "drastic_product");
  s.or_method = named("OrMethod", "probor", parse_or_method,
                      "max, probor, algebraic_sum, einstein_sum, hamacher_sum, bounded_sum or drastic_sum");
  s.defuzz_method = either("DefuzzMethod", "wtaver", "wtsum", "wtaver") ? DefuzzMethod::wtaver : DefuzzMethod::wtsum;
  s.imp_method = method("ImpMethod", "prod").first;
  s.agg_method = method("AggMethod", "sum").first;
}

// A variable section: its Name and Range, then each of its NumMFs term lines read by `term`.
template <typename Variable, typename ReadTerm>
Variable read_variable(const FisParser& p, const std::string& section_name, ReadTerm read_term) {
  const Section& sec = p.section(section_name);
  Variable variable;
  variable.name = p.quoted(p.get(sec, "Name"), "Name");
  read_range(p, sec, variable.range_min, variable.range_max);
  const int count = p.integer(p.get(sec, "NumMFs"), "NumMFs");
  for (int k = 1; k <= count; ++k) {
    const std::string key = fmt::format("MF{}", k);
    const Line& line = p.get(sec, key);
    variable.terms.push_back(read_term(line, parse_mf(p, line, key)));
  }
  return variable;
}

FuzzyInput read_input(const FisParser& p, int i) {
  return read_variable<FuzzyInput>(p, fmt::format("Input{}", i), [&](const Line& v, const MfLine& mf) {
    MembershipFunction f;
    f.name = mf.name;
    f.kind = parse_membership_kind(mf.type, fmt::format("{}:{}", p.source(), v.number));
    f.params = mf.params;
    if (f.params.size() != parameter_count(f.kind)) {
      p.fail(v.number, fmt::format("{} '{}' needs {} parameters, got {}", mf.type, mf.name, parameter_count(f.kind),
                                   f.params.size()));
    }
    return f;
  });
}

FuzzyOutput read_output(const FisParser& p, int o, int num_inputs) {
  return read_variable<FuzzyOutput>(p, fmt::format("Output{}", o), [&](const Line& v, const MfLine& mf) {
    if (mf.type != "constant" && mf.type != "linear") {
      p.fail(v.number, fmt::format("Sugeno output term '{}' must be constant or linear, got '{}'", mf.name, mf.type));
    }
    const bool linear = mf.type == "linear";
    const std::size_t want = linear ? static_cast<std::size_t>(num_inputs) + 1 : 1;
    if (mf.params.size() != want) {
      p.fail(v.number,
             fmt::format("{} term '{}' needs {} parameters, got {}", mf.type, mf.name, want, mf.params.size()));
    }
    return SugenoTerm{mf.name, linear, mf.params};
  });
}

struct TermIndices {
  std::vector<int> indices;
  std::vector<double> hedges;  // empty when none is hedged
};

// Whitespace-separated term indices ("1 -2.3 0"): the whole part names the term (negative =
// NOT), the fraction rounded to two digits is Octave's hedge, a tenth of its exponent.
TermIndices read_indices(const FisParser& p, const std::string& part, int line, const char* what) {
  TermIndices out;
  std::istringstream in(part);
  std::string item;
  bool hedged = false;
  while (in >> item) {
    const double d = p.number(item, line, what);
    const double whole = std::trunc(std::abs(d));
    const double hundredths = std::round(100.0 * (std::abs(d) - whole));
    if (whole > 1e6 || hundredths >= 100.0) {
      p.fail(line, fmt::format("{} index '{}' is not a term index (with a two-digit hedge fraction)", what, item));
    }
    const int index = static_cast<int>(whole);
    out.indices.push_back(d < 0 ? -index : index);
    out.hedges.push_back(index == 0 ? hedge::none : hundredths / 10.0);  // Octave ignores a hedge on 0
    hedged = hedged || out.hedges.back() != hedge::none;
  }
  if (!hedged) out.hedges.clear();
  return out;
}

// "a1 a2 ..., c1 c2 ... (w) : k"
FuzzyRule read_rule(const FisParser& p, const Line& line, int num_inputs, int num_outputs) {
  const std::string& t = line.text;
  const auto comma = t.find(',');
  const auto open = t.find('(', comma == std::string::npos ? 0 : comma);
  const auto close = t.find(')', open == std::string::npos ? 0 : open);
  const auto colon = t.find(':', close == std::string::npos ? 0 : close);
  if (comma == std::string::npos || open == std::string::npos || close == std::string::npos ||
      colon == std::string::npos) {
    p.fail(line.number, fmt::format("rule '{}' must look like 'a1 a2, c1 (weight) : connection'", t));
  }
  FuzzyRule rule;
  auto antecedents = read_indices(p, t.substr(0, comma), line.number, "antecedent");
  auto consequents = read_indices(p, t.substr(comma + 1, open - comma - 1), line.number, "consequent");
  rule.antecedents = std::move(antecedents.indices);
  rule.antecedent_hedges = std::move(antecedents.hedges);
  rule.consequents = std::move(consequents.indices);
  rule.consequent_hedges = std::move(consequents.hedges);
  rule.weight = p.number(trim(t.substr(open + 1, close - open - 1)), line.number, "weight");
  const double connection = p.number(trim(t.substr(colon + 1)), line.number, "connection");
  if (connection != 1.0 && connection != 2.0) p.fail(line.number, "connection must be 1 (AND) or 2 (OR)");
  rule.use_or = connection == 2.0;
  if (rule.antecedents.size() != static_cast<std::size_t>(num_inputs) ||
      rule.consequents.size() != static_cast<std::size_t>(num_outputs)) {
    p.fail(line.number, fmt::format("rule needs {} antecedents and {} consequents", num_inputs, num_outputs));
  }
  return rule;
}

// A term index as Octave writes it: "2", "-2", "1.3" (extremely), "-1.05" (not somewhat).
std::string format_index(int index, double hedge_exponent) {
  if (hedge_exponent == hedge::none) return fmt::format("{}", index);
  return fmt::format("{}{:.2f}", index < 0 ? "-" : "", std::abs(index) + hedge_exponent / 10.0);
}

}  // namespace

SugenoSystem parse_fis(std::string_view text, std::string_view source) {
  const FisParser p(text, source);
  const Section& sys = p.section("System");
  SugenoSystem s;
  s.name = p.find(sys, "Name") ? p.quoted(p.get(sys, "Name"), "Name") : std::string(source);
  const Line& type = p.get(sys, "Type");
  if (p.quoted(type, "Type") != "sugeno") {
    p.fail(type.number, fmt::format("Type {} is not supported: faultnav evaluates Sugeno systems", type.text));
  }
  const int num_inputs = p.integer(p.get(sys, "NumInputs"), "NumInputs");
  const int num_outputs = p.integer(p.get(sys, "NumOutputs"), "NumOutputs");
  const int num_rules = p.integer(p.get(sys, "NumRules"), "NumRules");
  read_methods(p, sys, s);
  for (int i = 1; i <= num_inputs; ++i) s.inputs.push_back(read_input(p, i));
  for (int o = 1; o <= num_outputs; ++o) s.outputs.push_back(read_output(p, o, num_inputs));
  for (const Line& line : p.section("Rules").raw) s.rules.push_back(read_rule(p, line, num_inputs, num_outputs));
  if (s.rules.size() != static_cast<std::size_t>(num_rules)) {
    throw Error(fmt::format("{}: NumRules={} but [Rules] has {} rules", source, num_rules, s.rules.size()));
  }
  validate(s, source);
  return s;
}

SugenoSystem load_fis(const std::filesystem::path& path) {
  return parse_fis(read_text_file(path, ".fis file"), path.string());
}

std::string format_fis(const SugenoSystem& s) {
  const auto num = [](double v) { return fmt::format("{:.17g}", v); };
  const auto vec = [](const std::vector<double>& v) { return fmt::format("[{:.17g}]", fmt::join(v, " ")); };
  std::string out;
  out += fmt::format("[System]\nName='{}'\nType='sugeno'\nVersion=2.0\nNumInputs={}\nNumOutputs={}\nNumRules={}\n",
                     s.name, s.inputs.size(), s.outputs.size(), s.rules.size());
  out += fmt::format("AndMethod='{}'\nOrMethod='{}'\nImpMethod='{}'\nAggMethod='{}'\nDefuzzMethod='{}'\n",
                     to_string(s.and_method), to_string(s.or_method), s.imp_method, s.agg_method,
                     s.defuzz_method == DefuzzMethod::wtaver ? "wtaver" : "wtsum");
  for (std::size_t i = 0; i < s.inputs.size(); ++i) {
    const auto& in = s.inputs[i];
    out += fmt::format("\n[Input{}]\nName='{}'\nRange=[{} {}]\nNumMFs={}\n", i + 1, in.name, num(in.range_min),
                       num(in.range_max), in.terms.size());
    for (std::size_t k = 0; k < in.terms.size(); ++k) {
      out += fmt::format("MF{}='{}':'{}',{}\n", k + 1, in.terms[k].name, to_string(in.terms[k].kind),
                         vec(in.terms[k].params));
    }
  }
  for (std::size_t o = 0; o < s.outputs.size(); ++o) {
    const auto& op = s.outputs[o];
    out += fmt::format("\n[Output{}]\nName='{}'\nRange=[{} {}]\nNumMFs={}\n", o + 1, op.name, num(op.range_min),
                       num(op.range_max), op.terms.size());
    for (std::size_t k = 0; k < op.terms.size(); ++k) {
      out += fmt::format("MF{}='{}':'{}',{}\n", k + 1, op.terms[k].name, op.terms[k].linear ? "linear" : "constant",
                         vec(op.terms[k].coefficients));
    }
  }
  out += "\n[Rules]\n";
  for (const auto& r : s.rules) {
    std::string line;
    for (std::size_t i = 0; i < r.antecedents.size(); ++i)
      line += fmt::format("{} ", format_index(r.antecedents[i], r.antecedent_hedge(i)));
    line.back() = ',';
    for (std::size_t o = 0; o < r.consequents.size(); ++o)
      line += fmt::format(" {}", format_index(r.consequents[o], r.consequent_hedge(o)));
    line += fmt::format(" ({}) : {}\n", num(r.weight), r.use_or ? 2 : 1);
    out += line;
  }
  return out;
}

}  // namespace faultnav
