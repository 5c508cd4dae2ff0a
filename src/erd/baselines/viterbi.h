// File: baselines/viterbi.h
//
// The VITERBI baseline of the video labelling task (ERD paper section 4.2, docs/spec/video.md 7.1):
// for each joint separately, every cell of the N x N grid is a state in every frame; the score of a
// path is the sum of the unaries log max(h_t(c), floor) of the per-frame detector's maps plus the
// pairwise log-potential -lambda * d(c_{t-1}, c_t), d the Euclidean distance between cell centres
// in cells (the "negative exponential of the distance" as a potential). Max-sum over the whole
// clip, then backtrack: offline, it sees the future frames. O(T N^4) per joint.
//
//   std::vector<Index> cells = viterbi_cells(maps_of_one_joint, T, 12, 0.5);
#pragma once

#include <vector>

#include "erd/core/types.h"

namespace erd::baselines {

// maps: [T, n * n] of one joint (row-major cells); the best path's cell per frame (ties: the
// lowest cell index).
std::vector<Index> viterbi_cells(const float* maps, Index T, Index n, double lambda,
                                 double floor = 1e-3);

}  // namespace erd::baselines
