// writeFileAtomically (libs/base): a reader sees the old file or the new one, never a part, and a failed
// write leaves the old file and no temporary behind.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "dtrrt/atomic_file.hpp"

namespace dtrrt {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dtrrt_atomic_file_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Everything in the directory but `keep`: temporaries that a write left behind.
  std::vector<std::string> strays(const std::string& keep) const {
    std::vector<std::string> found;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      if (entry.path().filename() != keep) found.push_back(entry.path().filename().string());
    }
    return found;
  }

  fs::path dir_;
};

std::string readAll(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Makes every write past `bytes` in this process fail with EFBIG (SIGXFSZ ignored), for the scope's life:
// the way to make a write fail halfway as any user, root included.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    ::getrlimit(RLIMIT_FSIZE, &old_);
    rlimit lower = old_;
    lower.rlim_cur = bytes;
    ok_ = ::setrlimit(RLIMIT_FSIZE, &lower) == 0;
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
  bool ok_ = false;
};

TEST_F(AtomicFileTest, WritesANewFileAndLeavesNothingElse) {
  ASSERT_TRUE(writeFileAtomically(path("a.json"), "{\"ok\": true}\n"));
  EXPECT_EQ(readAll(path("a.json")), "{\"ok\": true}\n");
  EXPECT_TRUE(strays("a.json").empty());
}

TEST_F(AtomicFileTest, ReplacesAnExistingFileAndKeepsItsMode) {
  ASSERT_TRUE(writeFileAtomically(path("a.csv"), "old\n"));
  ASSERT_EQ(::chmod(path("a.csv").c_str(), 0640), 0);
  ASSERT_TRUE(writeFileAtomically(path("a.csv"), "new\n"));
  EXPECT_EQ(readAll(path("a.csv")), "new\n");
  struct stat st {};
  ASSERT_EQ(::stat(path("a.csv").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640U);
  EXPECT_TRUE(strays("a.csv").empty());
}

TEST_F(AtomicFileTest, EmptyContentsMakeAnEmptyFile) {
  ASSERT_TRUE(writeFileAtomically(path("empty"), ""));
  EXPECT_TRUE(fs::exists(path("empty")));
  EXPECT_EQ(fs::file_size(path("empty")), 0U);
}

TEST_F(AtomicFileTest, AFailedWriteKeepsTheOldContentAndRemovesTheTemporary) {
  ASSERT_TRUE(writeFileAtomically(path("a.svg"), "<svg>old</svg>\n"));
  const std::string big(1 << 20, 'x');
  Expected<void> result;
  {
    FileSizeLimit limit(4096);
    ASSERT_TRUE(limit.ok());
    result = writeFileAtomically(path("a.svg"), big);
  }
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().find(path("a.svg")), std::string::npos) << result.error();
  EXPECT_NE(result.error().find("write"), std::string::npos) << result.error();
  EXPECT_NE(result.error().find("File too large"), std::string::npos) << result.error();
  EXPECT_EQ(readAll(path("a.svg")), "<svg>old</svg>\n");
  EXPECT_TRUE(strays("a.svg").empty());
}

TEST_F(AtomicFileTest, AMissingDirectoryIsNamedAndNothingIsCreated) {
  const auto result = writeFileAtomically(path("no/such/dir/a.json"), "{}");
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().find(path("no/such/dir/a.json")), std::string::npos) << result.error();
  EXPECT_NE(result.error().find("No such file or directory"), std::string::npos) << result.error();
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(AtomicFileTest, ATargetThatIsADirectoryIsRefusedAndLeftAlone) {
  fs::create_directories(path("out.csv"));
  const auto result = writeFileAtomically(path("out.csv"), "a,b\n");
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().find("rename"), std::string::npos) << result.error();
  EXPECT_TRUE(fs::is_directory(path("out.csv")));
  EXPECT_TRUE(strays("out.csv").empty());
}

TEST_F(AtomicFileTest, AStaleTemporaryOfOurPidIsReplaced) {
  // In a container a node has the same pid after every restart, so a temporary left by a run killed
  // mid-write has the name this run will pick. The names' counter is process-wide and this binary's earlier
  // tests advanced it, so cover the first 256.
  const std::string stale = path("a.txt.tmp." + std::to_string(::getpid()) + ".");
  for (int i = 0; i < 256; ++i) std::ofstream(stale + std::to_string(i)) << "half";
  ASSERT_TRUE(writeFileAtomically(path("a.txt"), "whole\n"));
  EXPECT_EQ(readAll(path("a.txt")), "whole\n");
}

// The property itself: a reader polling the file while it is rewritten sees one version or the other, whole.
TEST_F(AtomicFileTest, AConcurrentReaderNeverSeesAPartialFile) {
  const std::string a(256 * 1024, 'a');
  const std::string b(192 * 1024, 'b');
  ASSERT_TRUE(writeFileAtomically(path("f"), a));
  std::atomic<bool> done{false};
  std::atomic<int> torn{0};
  std::atomic<int> reads{0};
  std::thread reader([&] {
    while (!done) {
      const std::string seen = readAll(path("f"));
      if (seen != a && seen != b) ++torn;
      ++reads;
    }
  });
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(writeFileAtomically(path("f"), i % 2 == 0 ? b : a));
  done = true;
  reader.join();
  EXPECT_EQ(torn, 0) << "of " << reads << " reads";
  EXPECT_GT(reads, 0);
  EXPECT_TRUE(strays("f").empty());
}

}  // namespace
}  // namespace dtrrt
