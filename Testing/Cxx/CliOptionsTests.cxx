// The field table's rows as command-line options (Applications/lao/Options.h: one parser for `lao` and
// `lao-viewer`): each row with an option takes the ends of its range, refuses just outside them with one
// line naming the option and the range, leaves the default when not given, and a row added to the table
// is an option with its help.
#include "LAOCore/Error.h"
#include "LAOCore/ParameterTable.h"
#include "Options.h"
#include "TableTesting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace lao;
using namespace lao::cli;

namespace {
// The options of every row `frontEnd` offers, parsed from `args`, applied over `base`.
Settings parsed(const std::vector<std::string>& args, const Settings& base, FrontEnd frontEnd = kCLI) {
  CLI::App app("test", "lao-test");
  FieldTexts texts;
  for (const ParameterField& f : parameterFields())
    if (f.cli && f.offeredBy(frontEnd) && f.widget.kind != WidgetKind::Composite &&
        std::string(f.cli) != "--rays")
      addFieldOption(app, f, texts);
  std::vector<std::string> reversed(args.rbegin(), args.rend()); // CLI11 takes them last first
  app.parse(reversed);
  Settings s = base;
  applyFieldOptions(texts, s);
  return s;
}

std::string errorOf(const std::vector<std::string>& args, const Settings& base) {
  try {
    parsed(args, base);
  } catch (const CLI::ParseError& e) {
    return parseErrorLine(e);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

Settings movable() {
  Settings s;
  s.lodMode = LODMode::Auto; // light LOD's rule
  s.lao.offset = 0.0;        // below any radius
  return s;
}
} // namespace

TEST(CliOptions, EveryRowTakesItsRangeEndsAndRefusesJustOutside) {
  int rows = 0;
  for (const ParameterField& f : parameterFields()) {
    if (!f.cli || f.widget.kind == WidgetKind::Composite || std::string(f.cli) == "--rays") continue;
    ++rows;
    const Settings base = movable();
    EXPECT_TRUE(parsed({}, base) == base) << f.key << ": not given keeps the value";
    if (f.kind() == FieldKind::Bool) { // a flag: given, it sets the other value
      const Settings s = parsed({f.cli}, base);
      EXPECT_NE(numericValue(f, s), numericValue(f, base)) << f.cli;
      continue;
    }
    if (f.kind() == FieldKind::Enum) {
      for (int i = 0; i < std::get<EnumRef>(f.slot).count; ++i) {
        Settings want = base;
        setNumericValue(f, want, i);
        EXPECT_TRUE(parsed({f.cli, formatField(f, want)}, base) == want) << f.cli << " " << i;
      }
      const std::string err = errorOf({f.cli, "no-such-name"}, base);
      EXPECT_NE(err.find(f.cli), std::string::npos) << err;
      EXPECT_EQ(err.find('\n'), std::string::npos) << err;
      continue;
    }
    const Range r = fieldRange(f, base);
    for (double end : {r.lo, r.hi}) {
      if (!std::isfinite(end) || (end == r.lo && r.loOpen) || (end == r.hi && r.hiOpen)) continue;
      Settings want = base;
      setNumericValue(f, want, end);
      EXPECT_TRUE(parsed({f.cli, formatDouble(end)}, base) == want) << f.cli << " " << end;
    }
    for (bool upper : {false, true}) {
      const auto outside = test::justOutside(f, base, upper);
      if (!outside) continue;
      const double v = *outside;
      const std::string err = errorOf({f.cli, formatDouble(v)}, base);
      EXPECT_NE(err.find(cat(f.cli, " ")), std::string::npos) << f.key << ": " << err;
      EXPECT_NE(err.find(r.text()), std::string::npos) << f.key << ": " << err;
      EXPECT_EQ(err.find('\n'), std::string::npos) << err;
    }
    if (f.special.name) {
      Settings want = base;
      setNumericValue(f, want, f.special.value);
      EXPECT_TRUE(parsed({f.cli, f.special.name}, base) == want) << f.cli;
    }
  }
  EXPECT_GE(rows, 14);
}

// A row added to the table is an option of both programs, with its help, range and default.
TEST(CliOptions, ARowAddedToTheTableIsAnOption) {
  ParameterField row = parameterField("exposure"); // shares the exposure's member of Settings
  row.key = "testOnlySetting";
  row.json = "render.testOnly";
  row.cli = "--test-only";
  row.help = "a setting only this test declares";
  row.slot = +[](Settings& s) -> double& { return s.exposure; };
  addParameterField(row);
  CLI::App app("test", "lao-test");
  FieldTexts texts;
  addFieldOptions(app, FieldGroup::Render, texts);
  const std::string help = app.help();
  EXPECT_NE(help.find("--test-only"), std::string::npos) << help;
  EXPECT_NE(help.find("a setting only this test declares; (0, 100] (default 2)"), std::string::npos) << help;
  EXPECT_EQ(parsed({"--test-only", "7"}, Settings()).exposure, 7.0);
  removeParameterField("testOnlySetting");
}
