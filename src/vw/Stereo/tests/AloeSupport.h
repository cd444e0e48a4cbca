// opencv-doc's Aloe pair (Middlebury 2006, full size, 1282×1110) and its ground truth, and
// the scores every stereo test and benchmark reports on it. The ground truth aloeGT.png
// holds the left image's disparity in pixels (0 = unknown); in this library's convention
// (left(x, y) + d = right) a correct match has dx = −truth, dy = 0.
//
//   AloePair const aloe = load_aloe();          // GTEST_SKIP() first if !aloe_available()
//   DisparityScore s = score_against_truth(disparity, aloe.truth, kAloeRange);
#ifndef VW_STEREO_TESTS_ALOE_SUPPORT_H
#define VW_STEREO_TESTS_ALOE_SUPPORT_H

#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Math/Vector.h>

#include <cmath>
#include <filesystem>

namespace vw::stereo::test {

/// The disparity range every Aloe figure uses (the 224 disparities): dx ∈ [−223, 0].
inline constexpr int kAloeRange = 224;

inline std::filesystem::path aloe_dir() {
#ifdef VW_TEST_DATA_DIR
  return std::filesystem::path(VW_TEST_DATA_DIR) / "opencv";
#else
  return {};
#endif
}

inline bool aloe_available() {
  std::filesystem::path const dir = aloe_dir();
  return !dir.empty() && std::filesystem::exists(dir / "aloeL.jpg") && std::filesystem::exists(dir / "aloeR.jpg") &&
         std::filesystem::exists(dir / "aloeGT.png");
}

struct AloePair {
  ImageView<PixelGray<float>> left, right;  ///< gray, in [0, 1]
  ImageView<uint8> truth;                   ///< disparity in pixels, 0 = unknown
};

inline AloePair load_aloe() {
  AloePair pair;
  read_image(pair.left, (aloe_dir() / "aloeL.jpg").string());
  read_image(pair.right, (aloe_dir() / "aloeR.jpg").string());
  read_image(pair.truth, (aloe_dir() / "aloeGT.png").string());
  return pair;
}

struct DisparityScore {
  double bad = 0;      ///< share of the valid estimates more than `tolerance` px from the truth
  double density = 0;  ///< share of the scored pixels with a valid estimate
  long scored = 0;     ///< pixels with ground truth and x ≥ min_x
};

/// Scores a disparity of our convention over the pixels with ground truth and x ≥ min_x
/// (left of min_x the right image does not see the whole search range).
inline DisparityScore score_against_truth(ImageView<PixelMask<Vector2f>> const& disparity,
                                          ImageView<uint8> const& truth, int min_x, double tolerance = 2.0) {
  DisparityScore s;
  long valid = 0, bad = 0;
  for (int y = 0; y < truth.rows(); ++y)
    for (int x = min_x; x < truth.cols(); ++x) {
      if (truth(x, y) == 0) continue;
      ++s.scored;
      PixelMask<Vector2f> const d = disparity(x, y);
      if (!d.valid()) continue;
      ++valid;
      if (std::abs(-d.child().x() - double(truth(x, y))) > tolerance || std::abs(d.child().y()) > tolerance) ++bad;
    }
  s.density = s.scored ? double(valid) / double(s.scored) : 0;
  s.bad = valid ? double(bad) / double(valid) : 0;
  return s;
}

/// The same for a peer's horizontal disparity in its convention (right x = x − value), with
/// negative values (OpenCV's "no match" after dividing StereoBM/SGBM's fixed point by 16) invalid.
template <class PixelT>
DisparityScore score_peer_against_truth(ImageView<PixelT> const& peer, ImageView<uint8> const& truth, int min_x,
                                        double tolerance = 2.0) {
  ImageView<PixelMask<Vector2f>> ours(peer.cols(), peer.rows());
  for (int y = 0; y < peer.rows(); ++y)
    for (int x = 0; x < peer.cols(); ++x)
      if (double(peer(x, y)) >= 0) ours(x, y) = PixelMask<Vector2f>(Vector2f(-float(peer(x, y)), 0.0f));
  return score_against_truth(ours, truth, min_x, tolerance);
}

}  // namespace vw::stereo::test

#endif  // VW_STEREO_TESTS_ALOE_SUPPORT_H
