// File: train/windows.h
//
// Training windows and mini-batches for next-frame prediction (docs/spec/protocol.md 7.4-7.5, the
// SRNN recipe): from every normalised training stream, windows of `length` frames start at
// frame `first` and advance by `stride`; a window starting at a feeds frames a .. a+L-1
// and targets a+1 .. a+L, and is kept while a + L + 1 < n. Each epoch shuffles the windows
// and cuts them into consecutive batches (the last may be smaller). The denoising
// curriculum adds N(0, std^2) to every dim of a randomly chosen half of the input frames
// (a fair coin per frame and window), fresh each epoch; targets stay clean.
//
// Posture jitter (ours, not the reference's; off by default): one offset per window and dim,
// N(0, std^2) in normalised units, added to all its frames, inputs and targets alike. It
// simulates a subject whose resting posture the network has not seen: a network trained on
// six subjects otherwise learns their mean posture and pulls an unseen subject's first
// predicted frame towards it (docs/experiments/erd_posture_pull.md).
//
// Everything random is a function of (seed, epoch), so a resumed run rebuilds exactly the
// batches an uninterrupted one would have seen.
#pragma once

#include <vector>

#include "erd/core/frames.h"
#include "erd/core/rng.h"
#include "erd/data/streams.h"

namespace erd::train {

struct WindowSpec {
  Index length = 150;
  Index first = 16;
  Index stride = 100;
};

struct Window {
  Index stream;
  Index start;
};

// Auto-conditioning's schedule over a window of `steps` (Zhou, Li et al., ICLR 2018; the
// acLSTM code's get_condition_lst: 5 and 5): `ground_truth` steps fed the data, then
// `condition` steps fed the network's own previous output (flag 1), repeated from step 0.
std::vector<char> auto_condition_flags(Index steps, Index ground_truth, Index condition);

std::vector<Window> make_windows(const data::Streams& streams, const WindowSpec& spec);

// One epoch's batch order: a permutation of the windows from Rng(seed).split("shuffle")
// for this epoch.
std::vector<Index> epoch_order(Index windows, std::uint64_t seed, Index epoch);

// Fills x and y ([L, B, D], time-major) for windows order[begin .. begin + B), adding the
// curriculum noise of this epoch with standard deviation noise_std (0: none) and the posture
// jitter posture_std (0: none). Each window's L + 1 rows are read from `streams` once (from
// disk for a store).
void fill_batch(const data::Streams& streams, const std::vector<Window>& windows,
                const std::vector<Index>& order, Index begin, Index batch, const WindowSpec& spec,
                double noise_std, double posture_std, std::uint64_t seed, Index epoch, float* x,
                float* y);

}  // namespace erd::train
