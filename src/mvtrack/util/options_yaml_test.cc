#include "mvtrack/util/options_yaml.h"

#include <gtest/gtest.h>

namespace mvtrack {
namespace {

struct Inner {
  double sigma_px = 2.0;
  template <typename V>
  void VisitFields(V& v) {
    v("sigma_px", sigma_px, "pixel noise of a detection's centre [px]");
  }
};

struct Outer {
  int frames = 100;
  bool enabled = true;
  std::string name = "x";
  std::vector<double> values{1.0, 2.0};
  Inner inner;
  template <typename V>
  void VisitFields(V& v) {
    v("frames", frames);
    v("enabled", enabled);
    v("name", name);
    v("values", values);
    v("inner", inner);
  }
};

TEST(ReadOptions, FillsGivenKeysAndKeepsDefaults) {
  Outer o;
  ReadOptions(YAML::Load("frames: 7\ninner: {sigma_px: 0.5}\n"), "f.yaml", "", &o);
  EXPECT_EQ(o.frames, 7);
  EXPECT_TRUE(o.enabled);
  EXPECT_DOUBLE_EQ(o.inner.sigma_px, 0.5);
  EXPECT_EQ(o.values.size(), 2u);
}

TEST(ReadOptions, UnknownKeyNamesKeyFileAndLine) {
  Outer o;
  try {
    ReadOptions(YAML::Load("frames: 7\ninner:\n  sigma: 0.5\n"), "f.yaml", "tracking", &o);
    FAIL();
  } catch (const ParseError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("f.yaml:3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'sigma'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("tracking.inner"), std::string::npos) << msg;
  }
}

TEST(ReadOptions, AKeyThatIsNotANameIsAParseErrorAtItsLine) {
  // Found by the rig_config fuzzer: a list or map as a key used to escape as a yaml-cpp exception.
  Outer o;
  for (const char* text : {"frames: 7\n? [a, b]\n: 1\n", "frames: 7\n? {a: 1}\n: 1\n"}) {
    try {
      ReadOptions(YAML::Load(text), "f.yaml", "tracking", &o);
      FAIL() << text;
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("f.yaml:2"), std::string::npos) << msg;
      EXPECT_NE(msg.find("expected a key name"), std::string::npos) << msg;
    }
  }
}

TEST(ReadOptions, WrongTypeNamesKey) {
  Outer o;
  try {
    ReadOptions(YAML::Load("frames: many\n"), "f.yaml", "", &o);
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("frames: expected an integer, got 'many'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ReadOptions(YAML::Load("inner: {sigma_px: .nan}\n"), "f.yaml", "", &o), ParseError);
  EXPECT_THROW(ReadOptions(YAML::Load("values: 3\n"), "f.yaml", "", &o), ParseError);
}

TEST(WriteOptions, RoundTrips) {
  Outer o;
  o.frames = 42;
  o.inner.sigma_px = 0.25;
  o.values = {3.5};
  YAML::Emitter out;
  WriteOptions(out, o);
  Outer back;
  ReadOptions(YAML::Load(out.c_str()), "mem", "", &back);
  EXPECT_EQ(back.frames, 42);
  EXPECT_DOUBLE_EQ(back.inner.sigma_px, 0.25);
  ASSERT_EQ(back.values.size(), 1u);
  EXPECT_DOUBLE_EQ(back.values[0], 3.5);
}

TEST(WriteOptions, DocumentedFieldsBecomeCommentsAndStillRoundTrip) {
  Outer o;
  o.inner.sigma_px = 0.75;
  YAML::Emitter out;
  WriteOptions(out, o);
  const std::string text = out.c_str();
  EXPECT_NE(text.find("sigma_px: 0.75  # pixel noise of a detection's centre [px]"), std::string::npos) << text;
  Outer back;
  ReadOptions(YAML::Load(text), "mem", "", &back);
  EXPECT_DOUBLE_EQ(back.inner.sigma_px, 0.75);
}

// Numbers people read: the shortest decimal that reads back exactly, always with a '.'.
TEST(YamlDouble, ShortestExactAndRecognisableAsANumber) {
  EXPECT_EQ(YamlDouble(0.15), "0.15");
  EXPECT_EQ(YamlDouble(750.0), "750.0");
  EXPECT_EQ(YamlDouble(-1.6), "-1.6");
  EXPECT_EQ(YamlDouble(1e-12), "1.0e-12");
  for (double v : {0.1, 1.0 / 3.0, 1e-12, 2.5e20, -0.0903886121, 6.02214076e23}) {
    EXPECT_EQ(YAML::Load(YamlDouble(v)).as<double>(), v) << YamlDouble(v);
  }
}

struct Documented {
  Inner inner;
  double gain = 0.1;
  template <typename V>
  void VisitFields(V& v) {
    v("inner", inner, "the inner part");
    v("gain", gain, "a gain [1]");
  }
};

TEST(WriteOptions, NestedDescriptionFollowsItsKey) {
  YAML::Emitter out;
  WriteOptions(out, Documented());
  EXPECT_EQ(std::string(out.c_str()),
            "inner:  # the inner part\n  sigma_px: 2.0  # pixel noise of a detection's centre [px]\n"
            "gain: 0.1  # a gain [1]");
}

}  // namespace
}  // namespace mvtrack
