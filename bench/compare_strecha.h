// certigeo compare — real data: the Strecha Fountain-P11 / Herz-Jesu-P8 lists made in
// ../shared/data (see each scene's SOURCE.md).
//
//   abs_pose/query_NNNN.txt: "# K k11 .. k33" header, then X Y Z u v err inlier (inlier = the
//     ground-truth reprojection error < 2 px); GT pose gt_dense_cameras/NNNN.jpg.camera (R
//     camera-to-world, read with io/strecha.h).
//   pairs/IIII_JJJJ_matches.txt: x1 y1 x2 y2 sampson inlier; pairs/IIII_JJJJ_gt.txt: K_i, K_j, R,
//     t (X_j = R X_i + t, |t| in metres), E, F as rows of three.
//
// Subsampled cases (the paper's sizes) draw `n` matches with a fixed seed: round(n (1 - r))
// labelled inliers and the rest labelled outliers; when a file has too few real outliers the
// remainder are synthetic (abs pose: the 2-D point replaced by a uniform pixel in the image;
// rel pose: the second pixel replaced), counted in `synthetic_outliers`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/result.h"
#include "problems/absolute_pose/absolute_pose.h"
#include "problems/relative_pose/relative_pose.h"

namespace certigeo::bench {

struct StrechaAbsoluteCase {
  std::string label;                     ///< e.g. "fountain-P11 view 0003 (n=50)"
  absolute_pose::AbsolutePoseData data;
  absolute_pose::PoseModel truth;
  std::vector<bool> labelled_inlier;     ///< the file's GT label (synthetic outliers: false)
  int synthetic_outliers = 0;
};

struct StrechaRelativeCase {
  std::string label;
  relative_pose::RelativePoseData data;
  relative_pose::RelativePoseModel truth;  ///< X2 = R X1 + t, |t| = 1
  std::vector<bool> labelled_inlier;
  int synthetic_outliers = 0;
};

/// Scene folders under `dir`: `dir` itself when it has abs_pose/ or pairs/, else its
/// subfolders strecha_* that do; sorted.  Error when there are none.
io::Result<std::vector<std::string>> FindStrechaScenes(const std::string& dir);

/// Every abs_pose/query_*.txt of a scene, full size, sorted by view.
io::Result<std::vector<StrechaAbsoluteCase>> ReadStrechaAbsolute(const std::string& scene_dir,
                                                                 double epsilon_px);
/// Every pairs/*_matches.txt of a scene (with its _gt.txt), full size, sorted.
io::Result<std::vector<StrechaRelativeCase>> ReadStrechaRelative(const std::string& scene_dir,
                                                                 double epsilon);

/// n matches with round(n (1 - outlier_ratio)) labelled inliers (see the header comment).
/// Fails when the case has fewer than that many labelled inliers.
io::Result<StrechaAbsoluteCase> SubsampleAbsolute(const StrechaAbsoluteCase& full, int n,
                                                  double outlier_ratio, std::uint64_t seed);
io::Result<StrechaRelativeCase> SubsampleRelative(const StrechaRelativeCase& full, int n,
                                                  double outlier_ratio, std::uint64_t seed);

}  // namespace certigeo::bench
