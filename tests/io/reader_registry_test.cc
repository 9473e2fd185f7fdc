// The reader interface and its registry: dispatch by extension (case-insensitive), the
// one-line errors for an unknown, missing or unavailable format, what Reader::Read adds
// around a reader (a joints file it does not take, exceptions, the problem's path), and
// the registration checks.
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "constraint/io/reader.h"
#include "constraint/io/reader_registry.h"
#include "test_support.h"

namespace constraint {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A format that records what it was given: the problem's name says the options, and
// `throws` makes it throw instead.
class FakeReader final : public Reader {
 public:
  explicit FakeReader(std::string name = "fake", std::vector<std::string> extensions = {".fake", ".FK"},
                      bool joints = false, bool throws = false)
      : name_(std::move(name)), extensions_(std::move(extensions)), joints_(joints), throws_(throws) {}
  std::string name() const override { return name_; }
  std::vector<std::string> extensions() const override { return extensions_; }
  bool takes_joints_file() const override { return joints_; }

 private:
  StatusOr<Problem> DoRead(const std::string& path, const ReadOptions& options) const override {
    if (throws_) throw std::runtime_error("bad\nthing");
    if (path.find("refuse") != std::string::npos) return Status::Error(path + ": item: field\nbroken");
    Problem p;
    p.name = std::string(options.skip_unsupported_joints ? "skip" : "refuse") + "," +
             (options.apply_motions ? "motions" : "free") + "," + options.joints_path;
    return p;
  }
  std::string name_;
  std::vector<std::string> extensions_;
  bool joints_, throws_;
};

ReaderRegistry Registry() {
  ReaderRegistry r;
  RegisterBuiltinReaders(&r);
  r.Register(std::make_unique<FakeReader>());
  return r;
}

TEST(ReaderRegistryTest, ChoosesTheReaderByExtensionInAnyCase) {
  const ReaderRegistry r = Registry();
  EXPECT_THAT(r.names(), ElementsAre("mechanism JSON", "fake"));
  for (const std::string path : {"a.fake", "dir.json/b.FAKE", "c.Fk", "d.fk"}) {
    SCOPED_TRACE(path);
    StatusOr<const Reader*> reader = r.ReaderFor(path);
    ASSERT_TRUE(reader.ok()) << reader.status().message();
    EXPECT_EQ((*reader)->name(), "fake");
  }
  StatusOr<const Reader*> json = r.ReaderFor("models/x.JSON");
  ASSERT_TRUE(json.ok()) << json.status().message();
  EXPECT_EQ((*json)->name(), "mechanism JSON");
}

TEST(ReaderRegistryTest, ReadsAMechanismFileWhateverTheCaseOfItsExtension) {
  testing::ScratchDir dir;
  const std::string path = dir.Path("WRIST.JSON");
  std::filesystem::copy_file(testing::DataPath("mechanisms/spherical-wrist.json"), path);
  StatusOr<Problem> problem = Registry().Read(path, {});
  ASSERT_TRUE(problem.ok()) << problem.status().message();
  // The file's own content: the spherical wrist, three revolute links.
  EXPECT_EQ(problem->name, "spherical-wrist");
  EXPECT_EQ(problem->chain.links.size(), 3u);
  EXPECT_EQ(problem->path, path);
}

TEST(ReaderRegistryTest, AnUnknownOrMissingExtensionIsOneLineNamingTheFileAndTheFormats) {
  const ReaderRegistry r = Registry();
  StatusOr<Problem> unknown = r.Read("models/m.xyz", {});
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().message(),
            "models/m.xyz: unknown file format '.xyz' (known: mechanism JSON (.json), fake (.fake, .fk))");
  StatusOr<Problem> none = r.Read("models/model", {});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.status().message(),
            "models/model: no file extension to tell the format by (known: mechanism JSON (.json), "
            "fake (.fake, .fk))");
  StatusOr<Problem> broken = r.Read("a\nb.xyz", {});
  ASSERT_FALSE(broken.ok());
  EXPECT_THAT(broken.status().message(), HasSubstr("a\\nb.xyz: unknown file format"));
}

TEST(ReaderRegistryTest, AnUnavailableFormatSaysWhy) {
  ReaderRegistry r = Registry();
  r.RegisterUnavailable("STEP", {".step", ".STP"}, "the STEP plugin was not built");
  StatusOr<Problem> step = r.Read("m.Stp", {});
  ASSERT_FALSE(step.ok());
  EXPECT_EQ(step.status().message(), "m.Stp: cannot read STEP files: the STEP plugin was not built");
  EXPECT_EQ(r.FormatList(), "mechanism JSON (.json), fake (.fake, .fk), STEP (.step, .stp; not available)");
}

TEST(ReaderRegistryTest, OptionsReachTheReader) {
  ReaderRegistry r;
  r.Register(std::make_unique<FakeReader>("with joints", std::vector<std::string>{".wj"}, true));
  ReadOptions options;
  options.skip_unsupported_joints = true;
  options.apply_motions = false;
  options.joints_path = "j.json";
  StatusOr<Problem> p = r.Read("m.wj", options);
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_EQ(p->name, "skip,free,j.json");
  EXPECT_EQ(p->path, "m.wj");  // the reader left it empty
  StatusOr<Problem> defaults = r.Read("m.wj", {});
  ASSERT_TRUE(defaults.ok());
  EXPECT_EQ(defaults->name, "refuse,motions,");
}

TEST(ReaderRegistryTest, AJointsFileIsRefusedByAFormatThatHoldsItsOwnJoints) {
  ReadOptions options;
  options.joints_path = "j.json";
  StatusOr<Problem> json = Registry().Read("m.json", options);
  ASSERT_FALSE(json.ok());
  EXPECT_EQ(json.status().message(),
            "m.json: a joints file (j.json) was given, but a mechanism JSON file holds its own joints");
  StatusOr<Problem> fake = Registry().Read("m.fake", options);
  ASSERT_FALSE(fake.ok());
  EXPECT_THAT(fake.status().message(), HasSubstr("but a fake file holds its own joints"));
}

TEST(ReaderRegistryTest, ReadersErrorsAndExceptionsStayOneLine) {
  ReaderRegistry r;
  r.Register(std::make_unique<FakeReader>());
  r.Register(std::make_unique<FakeReader>("thrower", std::vector<std::string>{".throw"}, false, true));
  StatusOr<Problem> refused = r.Read("refuse.fake", {});
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().message(), "refuse.fake: item: field\\nbroken");
  StatusOr<Problem> thrown = r.Read("x.throw", {});
  ASSERT_FALSE(thrown.ok());
  EXPECT_EQ(thrown.status().message(), "x.throw: cannot read: bad\\nthing");
}

TEST(ReaderRegistryTest, RegistrationRefusesWhatWouldBeAmbiguous) {
  ReaderRegistry r = Registry();
  EXPECT_THROW(r.Register(nullptr), std::invalid_argument);
  EXPECT_THROW(r.Register(std::make_unique<FakeReader>()), std::invalid_argument);  // the name again
  EXPECT_THROW(r.Register(std::make_unique<FakeReader>("other", std::vector<std::string>{".JSON"})),
               std::invalid_argument);  // an extension taken, in another case
  EXPECT_THROW(r.Register(std::make_unique<FakeReader>("other", std::vector<std::string>{"step"})),
               std::invalid_argument);  // no dot
  EXPECT_THROW(r.Register(std::make_unique<FakeReader>("other", std::vector<std::string>{})),
               std::invalid_argument);
  EXPECT_THROW(r.Register(std::make_unique<FakeReader>("", std::vector<std::string>{".e"})),
               std::invalid_argument);
  EXPECT_THROW(r.RegisterUnavailable("fake2", {".fk"}, "why"), std::invalid_argument);
  EXPECT_THAT(r.names(), ElementsAre("mechanism JSON", "fake"));  // nothing half-added
}

}  // namespace
}  // namespace constraint
