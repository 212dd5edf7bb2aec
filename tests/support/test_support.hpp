#pragma once
// Helpers shared by the Qt Test executables.

#include <QtTest/QtTest>

#include <Eigen/Geometry>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pare::test {

/// ../shared/data beside the checkout (CI has it; a user's clone may not).
std::filesystem::path sharedDir();
/// ../shared itself (design docs, fixtures/).
std::filesystem::path sharedRoot();
/// tests/data in the source tree.
std::filesystem::path testDataDir();
/// resources/ in the source tree.
std::filesystem::path resourcesDir();

/// Rotation error [deg] and translation error [m] between two poses.
double rotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double translationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

/// "RE=..deg TE=..m" for failure messages.
std::string poseErrorText(const Eigen::Isometry3d& expected, const Eigen::Isometry3d& actual);

/// n points uniform in the cube [lo, hi)³ (std::mt19937 seeded with @p seed).
std::vector<Eigen::Vector3f> uniformPoints(std::size_t n, std::uint32_t seed, float lo, float hi);
/// An exactly flat n x n grid of points @p spacing apart at z = 0 (a floor: degenerate for ICP).
std::vector<Eigen::Vector3f> floorGrid(int n, float spacing);
/// A fixed, non-trivial rigid transform (0.7 rad about (1,2,3), translation (0.4, -1.2, 2.5)).
Eigen::Isometry3d knownTransform();

}  // namespace pare::test

/// Skips the current test when a file or folder under ../shared/data is missing.
#define PARE_REQUIRE_SHARED(relpath)                                                    \
  do {                                                                                  \
    const auto pare_shared_path_ = ::pare::test::sharedDir() / (relpath);               \
    if (!std::filesystem::exists(pare_shared_path_)) {                                  \
      QSKIP(qPrintable(QString("shared data not found: %1 (needs ../shared beside the " \
                               "checkout)")                                             \
                           .arg(QString::fromStdString(pare_shared_path_.string()))));  \
    }                                                                                   \
  } while (false)

/// The shared registration assertion (style.md rule 14): RE within degTol and TE within mTol.
#define PARE_EXPECT_POSE_NEAR(expected, actual, degTol, mTol)                       \
  do {                                                                              \
    const double pare_re_ = ::pare::test::rotationErrorDeg((expected), (actual));   \
    const double pare_te_ = ::pare::test::translationError((expected), (actual));   \
    QVERIFY2(pare_re_ <= (degTol) && pare_te_ <= (mTol),                            \
             qPrintable(QString("pose error %1 exceeds tolerance %2 deg / %3 m")    \
                            .arg(QString::fromStdString(                            \
                                ::pare::test::poseErrorText((expected), (actual)))) \
                            .arg(degTol)                                            \
                            .arg(mTol)));                                           \
  } while (false)
