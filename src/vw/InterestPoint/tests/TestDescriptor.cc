#include <vw/InterestPoint/Descriptor.h>
#include <vw/InterestPoint/Detector.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <list>
#include <numbers>
#include <random>
#include <vector>

using namespace vw;
using namespace vw::ip;

namespace {

/// A smooth random texture, known everywhere: a sum of Gaussian bumps of sigma 2.5..5.
struct Texture {
  struct Bump {
    double x, y, s, a;
  };
  std::vector<Bump> bumps;
  explicit Texture(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> pos(-70, 70), sig(2.5, 5), amp(-1, 1);
    for (int i = 0; i < 260; ++i) bumps.push_back({pos(rng), pos(rng), sig(rng), amp(rng)});
  }
  double operator()(double x, double y) const {
    double v = 0;
    for (Bump const& b : bumps) v += b.a * std::exp(-((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (2 * b.s * b.s));
    return v;
  }
};

/// The texture seen through a rotation by `angle` and a zoom by `zoom` about its origin,
/// which lands on pixel (c, c): image(p) = texture(R^-1 (p - c) / zoom).
ImageView<float> render(Texture const& t, int32 size, double angle, double zoom) {
  ImageView<float> im(size, size);
  double const c = (size - 1) / 2.0, ca = std::cos(angle), sa = std::sin(angle);
  for (int32 y = 0; y < size; ++y)
    for (int32 x = 0; x < size; ++x) {
      double const dx = x - c, dy = y - c;
      im(x, y) = float(t((ca * dx + sa * dy) / zoom, (-sa * dx + ca * dy) / zoom));
    }
  return im;
}

double correlation(Vector<float> const& a, Vector<float> const& b) {
  EXPECT_EQ(a.size(), b.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a(i), mb += b(i);
  ma /= double(a.size());
  mb /= double(b.size());
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += (a(i) - ma) * (b(i) - mb);
    aa += (a(i) - ma) * (a(i) - ma);
    bb += (b(i) - mb) * (b(i) - mb);
  }
  return ab / std::sqrt(aa * bb);
}

double norm(Vector<float> const& v) {
  double n2 = 0;
  for (float x : v) n2 += double(x) * x;
  return std::sqrt(n2);
}

double angle_difference(double a, double b) {
  double d = std::fmod(a - b, 2 * std::numbers::pi);
  if (d > std::numbers::pi) d -= 2 * std::numbers::pi;
  if (d < -std::numbers::pi) d += 2 * std::numbers::pi;
  return d;
}

/// The point at the centre of an image, at `scale`, with its strongest orientation.
InterestPoint centre_point(ImageInterestData<float> const& data, double scale) {
  float const c = float(data.cols() - 1) / 2;
  InterestPoint p(c, c, float(scale));
  std::vector<float> const o = dominant_orientations(data, p.x, p.y, p.scale);
  EXPECT_FALSE(o.empty());
  if (!o.empty()) p.orientation = o[0];
  return p;
}

struct Warp {
  double degrees, zoom;
};

/// Changes the working directory for a test, and back.
struct InDirectory {
  std::filesystem::path old = std::filesystem::current_path(), dir;
  explicit InDirectory(std::string const& name) : dir(std::filesystem::temp_directory_path() / name) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::filesystem::current_path(dir);
  }
  ~InDirectory() {
    std::filesystem::current_path(old);
    std::filesystem::remove_all(dir);
  }
};

} // namespace

// §11.5's first listing, as written, on a square's corners.
TEST(Descriptor, GuideListingPatch) {
  ImageView<float> source_image(60, 60);
  for (int32 y = 20; y < 40; ++y)
    for (int32 x = 20; x < 40; ++x) source_image(x, y) = 1;
  HarrisInterest<float> harris;
  InterestThreshold<float> thresholder(0.01f);
  SimpleInterestPointDetector<float> detector(&harris, &thresholder);
  std::vector<InterestPoint> points = interest_points(source_image, &detector);
  PatchDescriptor<float> pd;
  generate_descriptors(points, source_image, pd);
  ASSERT_GE(points.size(), 4u);
  for (InterestPoint const& p : points) {
    ASSERT_EQ(p.size(), 1681u);
    EXPECT_NEAR(norm(p.descriptor), 1.0, 1e-5);
  }
}

// §11.5's second listing: SIFT from the recorded history, each point from the plane at its
// scale, in that plane's pixels.
TEST(Descriptor, GuideListingSIFTFromHistory) {
  Texture const texture(3);
  ImageView<float> src = render(texture, 150, 0, 1.3);
  LoGInterest<float> log;
  InterestThreshold<float> thresholder(0.0001f);
  ScaledInterestPointDetector<float> detector(&log, &thresholder);
  ImageOctaveHistory<ImageInterestData<float> > history;
  detector.record_history(&history);
  std::vector<InterestPoint> points = interest_points(src, &detector);
  SIFT_Descriptor<float> sd;
  generate_descriptors(points, history, sd);
  ASSERT_GT(points.size(), 20u);
  for (InterestPoint const& p : points) {
    ASSERT_EQ(p.size(), 128u);
    EXPECT_NEAR(norm(p.descriptor), 1.0, 1e-5);
  }
  // A point of the second octave: its descriptor is the one of the plane's own pixels.
  for (InterestPoint const& p : points) {
    if (p.octave != 1) continue;
    std::size_t o;
    int k;
    history.locate(p.scale, o, k);
    InterestPoint local(p.x / 2, p.y / 2, p.scale / 2, 0, p.orientation);
    sd.compute_descriptor(history.octaves()[o][std::size_t(k)], local);
    for (std::size_t i = 0; i < 128; ++i) EXPECT_FLOAT_EQ(local.descriptor(i), p.descriptor(i));
    break;
  }
  // A std::list works the same.
  std::list<InterestPoint> listed(points.begin(), points.begin() + 3);
  for (InterestPoint& p : listed) p.descriptor = Vector<float>();
  generate_descriptors(listed, history, sd);
  EXPECT_FLOAT_EQ(listed.front().descriptor(5), points[0].descriptor(5));
}

// The same texture rotated and zoomed: at the corresponding point (scale times the zoom,
// orientation found on each image) the descriptors correlate above 0.97 (SIFT) and 0.95
// (the patch), and the orientations differ by the rotation; a point elsewhere does not
// (below 0.6).
TEST(Descriptor, InvariantToRotationAndScale) {
  Texture const texture(11);
  double const scale = 2.5;
  ImageView<float> ref = render(texture, 121, 0, 1);
  ImageInterestData<float> const ref_data(ref);
  InterestPoint ref_point = centre_point(ref_data, scale);
  SIFT_Descriptor<float> sd;
  PatchDescriptor<float> pd;
  InterestPoint ref_sift = ref_point, ref_patch = ref_point;
  sd.compute_descriptor(ref_data, ref_sift);
  pd.compute_descriptor(ref, ref_patch);

  for (Warp w : {Warp{30, 1}, Warp{90, 1}, Warp{0, 1.5}, Warp{30, 1.5}}) {
    double const angle = w.degrees * std::numbers::pi / 180;
    ImageView<float> im = render(texture, 181, angle, w.zoom);
    ImageInterestData<float> const data(im);
    InterestPoint p = centre_point(data, scale * w.zoom);
    EXPECT_NEAR(angle_difference(p.orientation, ref_point.orientation), angle, 0.05) << w.degrees << " degrees";
    InterestPoint sift = p, patch = p;
    sd.compute_descriptor(data, sift);
    pd.compute_descriptor(im, patch);
    EXPECT_GT(correlation(sift.descriptor, ref_sift.descriptor), 0.97) << w.degrees << " degrees, zoom " << w.zoom;
    EXPECT_GT(correlation(patch.descriptor, ref_patch.descriptor), 0.95) << w.degrees << " degrees, zoom " << w.zoom;
  }
  InterestPoint elsewhere(30, 80, float(scale), 0, ref_point.orientation);
  InterestPoint other_sift = elsewhere, other_patch = elsewhere;
  sd.compute_descriptor(ref_data, other_sift);
  pd.compute_descriptor(ref, other_patch);
  EXPECT_LT(correlation(other_sift.descriptor, ref_sift.descriptor), 0.6);
  EXPECT_LT(correlation(other_patch.descriptor, ref_patch.descriptor), 0.6);
}

// SIFT's histogram: a ramp's gradients all fall in one direction bin, and clamping at 0.2
// then renormalizing leaves every value at most 0.2 / its new norm.
TEST(Descriptor, SIFTOfARamp) {
  ImageView<float> ramp(41, 41);
  for (int32 y = 0; y < 41; ++y)
    for (int32 x = 0; x < 41; ++x) ramp(x, y) = float(0.1 * x);
  ImageInterestData<float> const data(ramp);
  InterestPoint p(20, 20, 1.5f, 0, 0);
  SIFT_Descriptor<float>().compute_descriptor(data, p);
  double in_bin0 = 0, total = 0;
  for (std::size_t i = 0; i < 128; ++i) {
    total += p.descriptor(i);
    if (i % 8 == 0) in_bin0 += p.descriptor(i);
  }
  EXPECT_NEAR(in_bin0 / total, 1.0, 1e-6);  // gradient along the orientation: bin 0 only
  EXPECT_NEAR(norm(p.descriptor), 1.0, 1e-5);
  // The 16 cells of a uniform gradient differ only by the Gaussian weight, symmetric.
  EXPECT_NEAR(p.descriptor(0), p.descriptor(15 * 8), 1e-6);
  EXPECT_NEAR(p.descriptor(5 * 8), p.descriptor(10 * 8), 1e-6);
  // Turning the point by 90 degrees moves the gradient to bin 6 (270 degrees relative).
  InterestPoint q(20, 20, 1.5f, 0, float(std::numbers::pi / 2));
  SIFT_Descriptor<float>().compute_descriptor(data, q);
  EXPECT_GT(q.descriptor(5 * 8 + 6), 0.1f);
  EXPECT_NEAR(q.descriptor(5 * 8), 0, 1e-6);
}

// The PCA descriptor: a basis made from patches, written to pca_basis.exr and pca_avg.exr,
// read back from the current directory; with as many components as the patches span, a
// training patch is rebuilt from its descriptor exactly (to float precision).
TEST(Descriptor, PCARoundTrip) {
  Texture const texture(5);
  ImageView<float> im = render(texture, 121, 0, 1);
  PatchDescriptor<float> pd;
  std::vector<InterestPoint> points;
  for (int i = 0; i < 12; ++i) points.emplace_back(float(30 + 5 * i), float(40 + 3 * i), 1.0f, 0, float(0.3 * i));
  std::vector<Vector<float>> patches;
  for (InterestPoint const& p : points) patches.push_back(pd.sample(im, p));
  PCABasis const made = make_pca_basis(patches, 11);  // 12 centred patches span 11 dimensions
  EXPECT_EQ(made.components(), 11);
  EXPECT_EQ(made.length(), 1681);

  InDirectory const here("vw_test_pca_round_trip");
  EXPECT_THROW(PCADescriptor<float>(), IOErr);  // no files yet
  write_pca_basis(made);
  PCADescriptor<float> pca;
  ASSERT_EQ(pca.size(), 11u);
  for (int32 i = 0; i < 1681; i += 97) {
    EXPECT_EQ(pca.basis().basis(i, 3), made.basis(i, 3));
    EXPECT_EQ(pca.basis().average(i, 0), made.average(i, 0));
  }
  generate_descriptors(points, im, pca);
  for (std::size_t k = 0; k < points.size(); ++k) {
    ASSERT_EQ(points[k].size(), 11u);
    double err = 0;
    for (int32 i = 0; i < 1681; ++i) {
      double v = made.average(i, 0);
      for (int32 c = 0; c < 11; ++c) v += double(points[k].descriptor(std::size_t(c))) * made.basis(i, c);
      err = std::max(err, std::abs(v - patches[k](std::size_t(i))));
    }
    EXPECT_LT(err, 1e-4) << "patch " << k;
  }
}

TEST(Descriptor, BadInput) {
  std::vector<InterestPoint> points{InterestPoint(1, 1)};
  EXPECT_THROW(generate_descriptors(points, ImageView<float>(), PatchDescriptor<float>()), ArgumentErr);
  EXPECT_THROW(generate_descriptors(points, ImageView<float>(4, 4, 2), SIFT_Descriptor<float>()), ArgumentErr);
  ImageOctaveHistory<ImageInterestData<float>> empty_history;
  EXPECT_THROW(generate_descriptors(points, empty_history, SIFT_Descriptor<float>()), LogicErr);
  std::vector<InterestPoint> none;
  generate_descriptors(none, ImageView<float>(), PatchDescriptor<float>());  // nothing to describe
}

TEST(Descriptor, PCABadInput) {
  InDirectory const here("vw_test_pca_bad_input");
  try {
    PCADescriptor<float> pca;
    FAIL() << "no exception";
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find("pca_basis.exr"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  std::vector<Vector<float>> two{Vector<float>(1681), Vector<float>(1681)};
  two[0](0) = 1;
  write_pca_basis(make_pca_basis(two, 1));
  std::filesystem::remove("pca_avg.exr");
  EXPECT_THROW(PCADescriptor<float>(), IOErr);
  EXPECT_THROW(make_pca_basis(two, 3), ArgumentErr);
  EXPECT_THROW(make_pca_basis({Vector<float>(5)}, 1), ArgumentErr);
  EXPECT_THROW(PCADescriptor<float>(make_pca_basis(std::vector<Vector<float>>(3, Vector<float>(5)), 1)), ArgumentErr);
}
