#include "orcamesh/observe/writer_liveness.hpp"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace orcamesh::observe {
namespace {

const WriterLiveness::WriterId kA{1}, kB{2};

// Two writers at 50 Hz for 2 s (0 to 2.0 s).
void two_streams(WriterLiveness& l) {
  for (int k = 0; k <= 100; ++k) {
    l.on_sample(kA, k * 0.02);
    l.on_sample(kB, k * 0.02);
  }
}

TEST(WriterLiveness, GivenWritersStreamingThenEachIsAliveAndNoneLostWhateverWhenTheReaderStarted) {
  WriterLiveness l(1.0);
  two_streams(l);
  const auto c = l.counts(2.0);
  EXPECT_EQ(c.alive, 2);
  EXPECT_EQ(c.lost, 0u);
}

TEST(WriterLiveness, GivenOneWriterStopsThenAfterTheLeaseItIsLostAndTheOtherStaysAlive) {
  WriterLiveness l(1.0);
  two_streams(l);
  for (int k = 101; k <= 200; ++k) l.on_sample(kA, k * 0.02);  // B stopped at 2.0 s
  EXPECT_EQ(l.counts(2.9).alive, 2);  // B silent for less than the lease
  const auto c = l.counts(4.0);
  EXPECT_EQ(c.alive, 1);
  EXPECT_EQ(c.lost, 1u);
}

TEST(WriterLiveness, GivenAGapLongerThanTheLeaseThenResumingCountsOneLossAndAliveAgain) {
  WriterLiveness l(1.0);
  two_streams(l);
  EXPECT_EQ(l.counts(3.5).lost, 2u);  // both silent for 1.5 s
  l.on_sample(kA, 3.5);
  l.on_sample(kB, 3.5);
  const auto c = l.counts(3.6);
  EXPECT_EQ(c.alive, 2);
  EXPECT_EQ(c.lost, 2u);  // each gap once: closed now, no longer open
  l.on_sample(kA, 3.4);   // a time that goes back changes nothing
  EXPECT_EQ(l.counts(3.6).lost, 2u);
}

TEST(WriterLiveness, ALeaseThatIsNotFiniteAndPositiveIsRefused) {
  EXPECT_THROW(WriterLiveness(0.0), std::invalid_argument);
  EXPECT_THROW(WriterLiveness(-1.0), std::invalid_argument);
  EXPECT_THROW(WriterLiveness(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace orcamesh::observe
