// The statistical extractor's pixel kernels against OpenCV's own operations,
// which are the reference.
#include "extraction_kernels.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <random>
#include <vector>

namespace handpose {
namespace {

// Random blobs and speckle over a 0/255 image, some touching its edges.
cv::Mat RandomMask(uint32_t seed, cv::Size size) {
  std::mt19937 rng(seed);
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  std::uniform_int_distribution<int> x(-10, size.width + 10), y(-10, size.height + 10), r(2, 25);
  for (int i = 0; i < 12; ++i) cv::circle(mask, {x(rng), y(rng)}, r(rng), 255, cv::FILLED);
  for (int i = 0; i < 200; ++i) {
    const cv::Point p(x(rng), y(rng));
    if (cv::Rect({}, size).contains(p)) mask.at<uint8_t>(p) ^= 255;
  }
  return mask;
}

// What TrimRim used before OutlinePixels: an erosion by a cross (past the
// image's edge "set"), the difference, the pixels left.
std::vector<cv::Point> OutlineByErosion(const cv::Mat& mask, const cv::Rect& box) {
  cv::Mat inner;
  cv::erode(mask(box), inner, cv::getStructuringElement(cv::MORPH_CROSS, {3, 3}));
  cv::bitwise_xor(mask(box), inner, inner);
  std::vector<cv::Point> points;
  cv::findNonZero(inner, points);
  for (cv::Point& p : points) p += box.tl();
  return points;
}

TEST(OutlinePixels, AreTheErosionsDifference) {
  // Widths under 64 pixels, and over (InOverlappingBlocks's blocks, the last
  // of 32 and of 64).
  const cv::Size size(163, 45);
  for (uint32_t seed = 0; seed < 40; ++seed) {
    const cv::Mat mask = RandomMask(seed, size);
    for (const cv::Rect& box :
         {cv::Rect({}, size), cv::Rect(0, 0, 20, 45), cv::Rect(7, 5, 30, 21),
          cv::Rect(50, 30, 113, 15), cv::Rect(3, 0, 1, 1), cv::Rect(9, 2, 90, 40)}) {
      std::vector<cv::Point> outline;
      OutlinePixels(mask, box, &outline);
      EXPECT_EQ(outline, OutlineByErosion(mask, box)) << "seed " << seed << " box " << box;
    }
  }
}

TEST(OutlinePixels, OfAFilledImageIsEmptyAndOfALonePixelThePixel) {
  const cv::Mat full(10, 12, CV_8UC1, cv::Scalar(255));
  std::vector<cv::Point> outline;
  OutlinePixels(full, cv::Rect(0, 0, 12, 10), &outline);
  EXPECT_TRUE(outline.empty());  // the image's edge does not make an outline
  cv::Mat lone = cv::Mat::zeros(10, 12, CV_8UC1);
  lone.at<uint8_t>(4, 5) = 255;
  OutlinePixels(lone, cv::Rect(0, 0, 12, 10), &outline);
  EXPECT_EQ(outline, std::vector<cv::Point>{cv::Point(5, 4)});
}

TEST(MedianOrSeed, IsTheMedianBlurOrTheSeed) {
  const cv::Size size(161, 40);
  for (uint32_t seed = 0; seed < 20; ++seed) {
    const cv::Mat weak = RandomMask(seed, size);
    cv::Mat seeds = cv::Mat::zeros(size, CV_8UC1);
    seeds.at<uint8_t>(seed % size.height, (7 * seed) % size.width) = 255;
    cv::Mat median;
    cv::medianBlur(weak, median, 3);
    for (const cv::Rect& region :
         {cv::Rect({}, size), cv::Rect(1, 1, 30, 20), cv::Rect(20, 10, 141, 30),
          cv::Rect(5, 3, 90, 25), cv::Rect(0, 0, 128, 40)}) {
      cv::Mat out(region.size(), CV_8UC1);
      MedianOrSeed(weak, seeds, region, &out);
      const cv::Mat expected = median(region) | seeds(region);
      EXPECT_EQ(cv::countNonZero(out != expected), 0) << "seed " << seed << " region " << region;
    }
  }
}

TEST(KthSmallest, IsWhatNthElementPutsAtK) {
  std::mt19937 rng(9);
  std::vector<float> spare;
  for (int trial = 0; trial < 400; ++trial) {
    const size_t n = 1 + trial % 300;
    // Distinct values, and few distinct values (ties round the pivots).
    std::uniform_real_distribution<float> value(0.2f, 3.0f);
    std::uniform_int_distribution<int> level(0, 4);
    std::vector<float> v(n);
    for (float& x : v) x = trial % 2 ? value(rng) : 0.5f * level(rng);
    for (const size_t k : {size_t{0}, n / 2, n - 1}) {
      std::vector<float> want = v, got = v;
      std::nth_element(want.begin(), want.begin() + k, want.end());
      ASSERT_EQ(KthSmallest(&got, k, &spare), want[k]) << n << " values, k " << k;
    }
  }
}

// A row whatever its length, as GCC's vector loop and InOverlappingBlocks
// split it, gives the bits its pixels give one at a time.
TEST(ClassifyRow, GivesEachPixelWhatItGivesAlone) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> level(0, 255), spread(1, 400), margin(0, 0.3f);
  ColourTest test;
  test.shadow = 0.45f, test.brighter = 1.4f, test.strong2 = 36, test.weak2 = 9, test.dark3 = 60;
  const cv::Vec3f gain(1.1f, 0.95f, 1.02f);
  for (const int n : {1, 31, 63, 64, 65, 90, 97, 128, 150, 191, 320}) {
    std::vector<uint8_t> bgr(3 * n);
    std::vector<float> mb(n), mg(n), mr(n), noise2(n), bright_margin(n);
    for (int i = 0; i < n; ++i) {
      mb[i] = level(rng), mg[i] = level(rng), mr[i] = level(rng);
      noise2[i] = spread(rng), bright_margin[i] = margin(rng);
      // Near the background half the time, so that every test answers both ways.
      for (int c = 0; c < 3; ++c) {
        const float mean = c == 0 ? mb[i] : c == 1 ? mg[i] : mr[i];
        bgr[3 * i + c] = static_cast<uint8_t>(i % 2 ? level(rng) : std::min(mean + 3, 255.0f));
      }
    }
    std::vector<uint8_t> strong(n), weak(n), strong1(n), weak1(n);
    std::vector<float> distance(n), brightness(n), distance1(n), brightness1(n);
    ClassifyRow(n, bgr.data(), gain, mb.data(), mg.data(), mr.data(), noise2.data(),
                bright_margin.data(), test, strong.data(), weak.data(), distance.data(),
                brightness.data());
    for (int i = 0; i < n; ++i) {
      ClassifyRow(1, &bgr[3 * i], gain, &mb[i], &mg[i], &mr[i], &noise2[i], &bright_margin[i], test,
                  &strong1[i], &weak1[i], &distance1[i], &brightness1[i]);
    }
    EXPECT_EQ(strong, strong1) << n << " pixels";
    EXPECT_EQ(weak, weak1) << n << " pixels";
    EXPECT_EQ(distance, distance1) << n << " pixels";  // bit for bit: the same operations
    EXPECT_EQ(brightness, brightness1) << n << " pixels";
    if (n > 1) {  // both answers
      EXPECT_GT(std::count(weak.begin(), weak.end(), 255), 0) << n << " pixels";
      EXPECT_LT(std::count(weak.begin(), weak.end(), 255), n) << n << " pixels";
    }
  }
}

TEST(TextureHiddenRow, GivesEachPixelWhatItGivesAlone) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> sum(0, 25 * 255.0f), mean(0, 255), variance(0, 400);
  for (const int n : {1, 33, 64, 65, 90, 97, 150, 200}) {
    // Column sums for the row's pixels and the window's 4 columns past them.
    std::vector<float> a(n + 4), aa(n + 4), ab(n + 4), mb(n), vb(n);
    for (int i = 0; i < n + 4; ++i) {
      a[i] = sum(rng) / 5, aa[i] = a[i] * a[i] / 5 * (1 + variance(rng) / 400);
      ab[i] = a[i] * mean(rng) / 5;
    }
    for (int i = 0; i < n; ++i) mb[i] = mean(rng), vb[i] = variance(rng);
    std::vector<uint8_t> weak(n, 0), weak1(n, 0);
    for (int i = 0; i < n; i += 7) weak[i] = weak1[i] = 255;  // set stays set
    const float per_pixel = 1.0f / 25, min_var = 16, max_ncc2 = 0.25f;
    TextureHiddenRow(n, {a.data(), aa.data(), ab.data()}, mb.data(), vb.data(), per_pixel, min_var,
                     max_ncc2, weak.data());
    for (int i = 0; i < n; ++i) {
      TextureHiddenRow(1, {&a[i], &aa[i], &ab[i]}, &mb[i], &vb[i], per_pixel, min_var, max_ncc2,
                       &weak1[i]);
    }
    EXPECT_EQ(weak, weak1) << n << " pixels";
  }
}

TEST(WindowSums, AreTheBoxFiltersOfAAaAndAb) {
  // The sums inside `area` of windows whose rows and columns past `bounds`
  // repeat its edge: OpenCV's unnormalised box filter over `bounds` with
  // BORDER_REPLICATE.
  const cv::Size size(70, 50);
  cv::RNG rng(7);
  cv::Mat a(size, CV_32FC1), b(size, CV_32FC1);
  rng.fill(a, cv::RNG::UNIFORM, 0, 255);
  rng.fill(b, cv::RNG::UNIFORM, 0, 255);
  const int side = 2 * WindowSums::kRadius + 1;
  for (const cv::Rect& bounds : {cv::Rect({}, size), cv::Rect(5, 3, 60, 40)}) {
    for (const cv::Rect& area : {bounds, cv::Rect(bounds.x, bounds.y + 7, 31, 20),
                                 cv::Rect(bounds.x + 20, bounds.y + 10, 30, 25)}) {
      std::array<cv::Mat, 3> expected;
      const cv::Mat aa = a.mul(a), ab = a.mul(b);
      const std::array<const cv::Mat*, 3> planes = {&a, &aa, &ab};
      for (int k = 0; k < 3; ++k) {
        cv::boxFilter((*planes[k])(bounds), expected[k], CV_32F, {side, side}, {-1, -1}, false,
                      cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
      }
      WindowSums window(a, b, area, bounds);
      for (int y = area.y; y < area.br().y; ++y) {
        const WindowSums::Columns columns = window.NextColumns();
        const std::array<const float*, 3> column = {columns.a, columns.aa, columns.ab};
        for (int k = 0; k < 3; ++k) {
          for (int x = 0; x < area.width; ++x) {
            float got = 0;
            for (int d = 0; d < side; ++d) got += column[k][x + d];
            const float want = expected[k].at<float>(y - bounds.y, area.x + x - bounds.x);
            ASSERT_NEAR(got, want, 1e-5f * std::max(1.0f, want))
                << "sum " << k << " at " << cv::Point(area.x + x, y) << " area " << area;
          }
        }
      }
    }
  }
}

TEST(WindowMaxima7x7, AreTheIsolatedDilation) {
  // Every pixel of each area, as points: those whose window the area cuts
  // and those near the image's right edge (the vector path reads a column
  // past the window) included.
  const cv::Size size(70, 50);
  cv::Mat src(size, CV_32FC1);
  cv::RNG(5).fill(src, cv::RNG::UNIFORM, 0, 1000);
  for (const cv::Rect& area : {cv::Rect({}, size), cv::Rect(0, 0, 9, 50), cv::Rect(13, 4, 40, 30),
                               cv::Rect(60, 45, 10, 5), cv::Rect(20, 20, 1, 1)}) {
    cv::Mat want;
    cv::dilate(src(area), want, cv::getStructuringElement(cv::MORPH_RECT, {7, 7}), {-1, -1}, 1,
               cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);
    std::vector<cv::Point> points;
    for (int y = 0; y < area.height; ++y) {
      for (int x = 0; x < area.width; ++x) points.push_back(area.tl() + cv::Point(x, y));
    }
    std::vector<float> got(points.size());
    WindowMaxima7x7(src, area, points, got.data());
    for (size_t i = 0; i < points.size(); ++i) {
      const cv::Point at = points[i] - area.tl();
      ASSERT_EQ(got[i], want.at<float>(at)) << "area " << area << " at " << at;
    }
  }
}

TEST(CoreWindowSums, AreTheErodedMasksWindowsPixelByPixel) {
  // The core: OpenCV's erosion of the box, which reads the mask round it.
  // The windows: the core's pixels and colours in the 5x5 window round each
  // pixel of the box, inside it, summed pixel by pixel (what TrimRim did
  // before).
  const cv::Size size(164, 48);
  cv::Mat bgr(size, CV_8UC3);
  cv::RNG(11).fill(bgr, cv::RNG::UNIFORM, 0, 256);
  CoreWindowSums sums;
  for (uint32_t seed = 0; seed < 10; ++seed) {
    const cv::Mat mask = RandomMask(seed, size);
    for (const cv::Rect& box :
         {cv::Rect({}, size), cv::Rect(5, 7, 33, 20), cv::Rect(60, 0, 4, 3), cv::Rect(0, 1, 64, 4),
          cv::Rect(30, 2, 1, 45), cv::Rect(10, 5, 90, 30)}) {
      cv::Mat core;
      cv::erode(mask(box), core, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
      sums.Compute(bgr, mask, box);
      for (int y = 0; y < box.height; ++y) {
        for (int x = 0; x < box.width; ++x) {
          const cv::Point p = box.tl() + cv::Point(x, y);
          ASSERT_EQ(sums.InCore(p), core.at<uint8_t>(y, x) != 0) << "seed " << seed << " at " << p;
          const cv::Rect window = cv::Rect(x - 2, y - 2, 5, 5) & cv::Rect({}, box.size());
          cv::Vec4i want(0, 0, 0, 0);
          for (int v = window.y; v < window.br().y; ++v) {
            for (int u = window.x; u < window.br().x; ++u) {
              if (!core.at<uint8_t>(v, u)) continue;
              const cv::Vec3b& c = bgr.at<cv::Vec3b>(box.tl() + cv::Point(u, v));
              want += cv::Vec4i(1, c[0], c[1], c[2]);
            }
          }
          ASSERT_EQ(sums.Window(p), want) << "seed " << seed << " box " << box << " at " << p;
        }
      }
    }
  }
}

// The holes findContours finds (RETR_CCOMP), filled as the extractor fills
// them (drawContours, FILLED): the oracle of FindHoles.
cv::Mat FilledByContours(const cv::Mat& mask, const cv::Rect& box, int* holes) {
  std::vector<std::vector<cv::Point>> contours, inner;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(mask(box).clone(), contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
  for (size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] >= 0) inner.push_back(contours[i]);
  }
  *holes = static_cast<int>(inner.size());
  cv::Mat filled = mask.clone();
  cv::Mat in_box = filled(box);
  if (!inner.empty()) cv::drawContours(in_box, inner, -1, 255, cv::FILLED);
  return filled;
}

TEST(FindHoles, AreFindContoursHolesPixelForPixel) {
  // Random masks, rings (a hole for certain) and the same ring opened, and
  // speckle of single unset pixels in a filled square (noise's holes).
  const cv::Size size(60, 44);
  int with_holes = 0, without = 0;
  for (uint32_t seed = 0; seed < 300; ++seed) {
    cv::Mat mask = RandomMask(seed, size);
    if (seed % 3 == 1) {
      mask.setTo(0);
      cv::circle(mask, {30, 22}, 12, 255, 3);
      if (seed % 2) cv::line(mask, {30, 22}, {30, 0}, 0, 2);  // opened to the top
      mask.at<uint8_t>(seed % size.height, (5 * seed) % size.width) ^= 255;
    } else if (seed % 3 == 2) {
      mask.setTo(0);
      mask(cv::Rect(8, 6, 40, 30)).setTo(255);
      std::mt19937 rng(seed);
      for (int i = 0; i < 12; ++i) {
        mask.at<uint8_t>(7 + rng() % 28, 9 + rng() % 38) = 0;
      }
    }
    const cv::Rect box = cv::boundingRect(mask);
    if (box.empty()) continue;
    RunPieces pieces;
    FindRunPieces(mask, &pieces);
    Holes holes;
    FindHoles(pieces.runs, box, &holes);
    int expected_holes = 0;
    const cv::Mat want = FilledByContours(mask, box, &expected_holes);
    (expected_holes > 0 ? with_holes : without)++;
    EXPECT_EQ(holes.boxes.size(), static_cast<size_t>(expected_holes)) << "seed " << seed;
    // Filling the holes' runs sets what drawContours sets.
    cv::Mat got = mask.clone();
    for (const PixelRun& run : holes.runs) {
      ASSERT_TRUE(holes.boxes[run.piece].contains({run.from, run.y})) << "seed " << seed;
      got(cv::Rect(run.from, run.y, run.to - run.from, 1)).setTo(255);
    }
    EXPECT_EQ(cv::countNonZero(got != want), 0) << "seed " << seed;
  }
  EXPECT_GT(with_holes, 60);  // both answers are tried
  EXPECT_GT(without, 30);
}

}  // namespace
}  // namespace handpose
