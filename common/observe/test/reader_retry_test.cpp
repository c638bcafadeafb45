#include "orcamesh/observe/reader_retry.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

namespace orcamesh::observe {
namespace {

/// The times (s) at which `r` said to make the reader again, asked every 0.1 s from t0 to t1
/// with `matched` of `writers`.
std::vector<double> remakes_between(ReaderRetry& r, double t0, double t1, int matched, int writers) {
  std::vector<double> at;
  for (int k = 0; t0 + 0.1 * k <= t1 + 1e-9; ++k) {
    const double t = t0 + 0.1 * k;
    if (r.update(t, matched, writers)) at.push_back(t);
  }
  return at;
}

TEST(ReaderRetry, GivenAReaderThatNeverMatchesThenItIsMadeAgainAfter3ThenEach6_12_24AndEvery48s) {
  ReaderRetry r;
  const std::vector<double> at = remakes_between(r, 0.0, 200.0, 0, 1);
  ASSERT_GE(at.size(), 6u);
  const std::vector<double> expected = {3.0, 9.0, 21.0, 45.0, 93.0, 141.0};
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(at[k], expected[k], 0.15) << k;
  EXPECT_EQ(r.remakes(), at.size());
  EXPECT_TRUE(r.short_of_writers());
  EXPECT_DOUBLE_EQ(r.wait_s(), 48.0);
}

TEST(ReaderRetry, GivenAReaderThatMatchesWithinItsWaitThenItIsNeverMadeAgain) {
  ReaderRetry r;
  EXPECT_TRUE(remakes_between(r, 0.0, 2.9, 0, 1).empty());
  EXPECT_TRUE(remakes_between(r, 3.0, 60.0, 1, 1).empty());
  EXPECT_FALSE(r.short_of_writers());
  EXPECT_EQ(r.remakes(), 0u);
}

// A restarted writer: the reader matched for a minute, then discovery shows a new writer it
// has not matched yet. It gets its whole first wait from then, not from the reader's creation.
TEST(ReaderRetry, GivenAWriterThatAppearsLateThenTheWaitCountsFromWhenTheReaderWasShort) {
  ReaderRetry r;
  EXPECT_TRUE(remakes_between(r, 0.0, 60.0, 1, 1).empty());
  EXPECT_FALSE(r.update(60.1, 1, 2));  // the new writer is shown, not yet matched
  EXPECT_TRUE(r.short_of_writers());
  EXPECT_FALSE(r.update(63.0, 1, 2));
  EXPECT_TRUE(r.update(63.2, 1, 2));
}

// Fewer matched than shown is short, a stats topic's 4 writers of which 1 lost included.
TEST(ReaderRetry, GivenOneOfSeveralWritersUnmatchedThenTheReaderIsShortAndMadeAgain) {
  ReaderRetry r;
  EXPECT_FALSE(r.update(0.0, 3, 4));
  EXPECT_TRUE(r.short_of_writers());
  EXPECT_TRUE(r.update(3.0, 3, 4));
}

TEST(ReaderRetry, GivenAReaderThatMatchedEveryWriterAgainThenTheNextWaitIsTheFirstAgain) {
  ReaderRetry r;
  EXPECT_EQ(remakes_between(r, 0.0, 22.0, 0, 1).size(), 3u);  // at 3, 9, 21: the wait is now 24 s
  EXPECT_DOUBLE_EQ(r.wait_s(), 24.0);
  EXPECT_FALSE(r.update(22.1, 1, 1));
  EXPECT_DOUBLE_EQ(r.wait_s(), 3.0);
  EXPECT_FALSE(r.update(30.0, 0, 1));
  EXPECT_TRUE(r.update(33.0, 0, 1));
  EXPECT_EQ(r.remakes(), 4u);  // the count stays: it is the report's
}

TEST(ReaderRetry, GivenNoWriterShownThenTheReaderIsNeverShortNorMadeAgain) {
  ReaderRetry r;
  EXPECT_TRUE(remakes_between(r, 0.0, 100.0, 0, 0).empty());
  EXPECT_FALSE(r.short_of_writers());
}

TEST(ReaderRetry, GivenBadParamsThenConstructionThrows) {
  EXPECT_THROW(ReaderRetry({0.0, 4}), std::invalid_argument);
  EXPECT_THROW(ReaderRetry({std::numeric_limits<double>::quiet_NaN(), 4}), std::invalid_argument);
  EXPECT_THROW(ReaderRetry({3.0, 17}), std::invalid_argument);
}

}  // namespace
}  // namespace orcamesh::observe
