// Rigid transform files: text, JSON, NPY; validation, orthonormalisation, full-precision output.

#include <pare/error.hpp>
#include <pare/io/transform_io.hpp>

#include <QtTest/QtTest>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "io_error.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

using pare::test::ioErrorOf;

namespace {

void writeBytes(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string readAll(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A rigid transform with awkward numbers: rotation about (1, 2, 3) by 0.7 rad.
Eigen::Isometry3d sampleTransform() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, -2.5e-7, 12345.678901234567);
  return T;
}

std::string rowsText(const Eigen::Matrix4d& M, const char* sep, const char* rowEnd) {
  std::string s;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      s += QString::number(M(r, c), 'g', 17).toStdString() + (c < 3 ? sep : "");
    }
    s += rowEnd;
  }
  return s;
}

std::string npy4x4(const Eigen::Matrix4d& M, const std::string& shape = "(4, 4)") {
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': " + shape + ", }";
  while ((10 + dict.size() + 1) % 64 != 0) dict += ' ';
  dict += '\n';
  std::string out = "\x93NUMPY\x01";
  out += '\0';
  const auto length = static_cast<std::uint16_t>(dict.size());
  out.append(reinterpret_cast<const char*>(&length), 2);
  out += dict;
  const std::size_t count = shape == "(3, 3)" ? 9 : 16;
  for (std::size_t i = 0; i < count; ++i) {
    const double v = M(static_cast<int>(i / 4), static_cast<int>(i % 4));
    out.append(reinterpret_cast<const char*>(&v), 8);
  }
  return out;
}

bool bitIdentical(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 16) == 0;
}

}  // namespace

class TestTransformIo : public pare::test::TempFileTest {
  Q_OBJECT

private Q_SLOTS:
  void initTestCase() { QVERIFY(tempDirValid()); }

  void readsFormats_data() {
    QTest::addColumn<QString>("name");
    QTest::addColumn<QByteArray>("content");
    const Eigen::Matrix4d M = sampleTransform().matrix();
    const auto row = [](const char* tag, const char* name, const std::string& s) {
      QTest::newRow(tag) << QString(name) << QByteArray::fromStdString(s);
    };
    row("text 4x4", "t.txt", rowsText(M, " ", "\n"));
    row("text one line, commas", "t.txt",
        rowsText(M, ", ", ", ").substr(0, rowsText(M, ", ", ", ").size() - 2));
    row("text comments, tabs, CRLF", "t.log",
        "# T_target_source\r\n" + rowsText(M, "\t", "  # row\r\n"));
    row("text numpy print", "t.txt",
        "[[" + rowsText(M, " ", "]\n [").substr(0, rowsText(M, " ", "]\n [").size() - 3) + "]");
    row("json T_target_source", "t.json",
        "{\"T_target_source\": [[" +
            rowsText(M, ", ", "], [").substr(0, rowsText(M, ", ", "], [").size() - 4) + "]]}");
    row("json transform 16 numbers", "t.json",
        "{\"name\": \"a \\\"b\\\" \\u00e9\", \"meta\": {\"x\": [1, 2, {}]}, \"ok\": true, \"n\": "
        "null,\n \"transform\": [" +
            rowsText(M, ", ", ", ").substr(0, rowsText(M, ", ", ", ").size() - 2) + "]}");
    row("json matrix", "t.JSON",
        "{\"matrix\": [" + rowsText(M, ",", ",").substr(0, rowsText(M, ",", ",").size() - 1) +
            "]}");
    row("json bare 4x4", "t.json",
        "[[" + rowsText(M, ",", "],[").substr(0, rowsText(M, ",", "],[").size() - 3) + "]]");
    row("npy 4x4", "t.npy", npy4x4(M));
    row("npy 16", "t16.npy", npy4x4(M, "(16,)"));
  }
  void readsFormats() {
    QFETCH(QString, name);
    QFETCH(QByteArray, content);
    const fs::path file = tempPath(name);
    writeBytes(file, content.toStdString());
    const Eigen::Isometry3d T = pare::io::readTransform(file);
    // %.17g text and binary float64 keep every bit; the rotation is already exact.
    QVERIFY2(bitIdentical(T.matrix(), sampleTransform().matrix()),
             qPrintable(QString::fromStdString(pare::io::formatTransform(T))));
  }

  void readsGroundTruthNpy() {
    PARE_REQUIRE_SHARED("3dmatch-demo-geotr/gt.npy");
    const Eigen::Isometry3d T =
        pare::io::readTransform(pare::test::sharedDir() / "3dmatch-demo-geotr/gt.npy");
    // Values from 3dmatch-demo-geotr/MANIFEST.md (9 digits).
    Eigen::Matrix4d expected;
    expected << 0.955870957, -0.153546928, 0.250321789, 0.431465304,  //
        0.174606982, 0.982516407, -0.064087785, 0.009413462,          //
        -0.236118994, 0.104973654, 0.966004212, 0.297113475,          //
        0, 0, 0, 1;
    // The stored rotation is off SO(3) by 7e-5 (max |R^T R - I|, python3 on the raw bytes), so
    // projecting it moves entries by up to ~4e-5; the translation is kept exactly.
    QVERIFY2((T.matrix() - expected).cwiseAbs().maxCoeff() < 1e-4,
             qPrintable(QString::fromStdString(pare::io::formatTransform(T))));
    QCOMPARE(T.translation().x(), 0.431465304);
    QCOMPARE(T.translation().z(), 0.297113475);
    const Eigen::Matrix3d R = T.linear();
    QVERIFY((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-14);
    QVERIFY(std::abs(R.determinant() - 1.0) < 1e-14);
  }

  void readsSharedTextTransforms() {
    PARE_REQUIRE_SHARED("lidar-koide3/small_gicp/T_target_source.txt");
    const fs::path folder = pare::test::sharedDir() / "lidar-koide3";
    const Eigen::Isometry3d a = pare::io::readTransform(folder / "small_gicp/T_target_source.txt");
    const Eigen::Isometry3d b = pare::io::readTransform(folder / "fast_gicp/relative.txt");
    QCOMPARE(a.translation().x(), 0.488882);
    QCOMPARE(b.translation().x(), 0.485657);
    // Two reference alignments of the same scan pair. Computed from the raw files with python3:
    // 0.217 deg / 0.0194 m apart (the MANIFEST's "~3 mm / 0.1 deg" is an underestimate).
    PARE_EXPECT_POSE_NEAR(a, b, 0.3, 0.025);
    const double re = pare::test::rotationErrorDeg(a, b);
    QVERIFY2(re > 0.15, qPrintable(QString::number(re)));  // they really are different files
  }

  void orthonormalisesNearlyRigidMatrices() {
    Eigen::Matrix4d M = sampleTransform().matrix();
    M(0, 1) += 4e-4;  // within the 1e-3 tolerance
    M(2, 2) -= 3e-4;
    std::vector<double> rowMajor;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) rowMajor.push_back(M(r, c));
    }
    const Eigen::Isometry3d T = pare::io::transformFromRowMajor(rowMajor.data(), "test");
    const Eigen::Matrix3d R = T.linear();
    QVERIFY((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-14);
    QVERIFY(std::abs(R.determinant() - 1.0) < 1e-14);
    QVERIFY((R - sampleTransform().linear()).cwiseAbs().maxCoeff() < 1e-3);
    QVERIFY(T.translation() == sampleTransform().translation());
    QVERIFY(T.matrix().row(3) == Eigen::RowVector4d(0, 0, 0, 1));
  }

  void rejectsBadFiles_data() {
    QTest::addColumn<QString>("name");
    QTest::addColumn<QByteArray>("content");  // null: do not create the file
    QTest::addColumn<QString>("keyword");
    const Eigen::Matrix4d M = sampleTransform().matrix();
    const std::string good = rowsText(M, " ", "\n");
    const auto row = [](const char* tag, const char* name, const std::string& s,
                        const char* keyword) {
      QTest::newRow(tag) << QString(name) << QByteArray::fromStdString(s) << QString(keyword);
    };
    QTest::newRow("missing") << "nothere.txt" << QByteArray() << "not found";
    row("empty", "e.txt", "", "empty");
    row("15 numbers", "15.txt", good.substr(0, good.rfind(' ')) + "\n", "found 15");
    row("17 numbers", "17.txt", good + "1\n", "found 17");
    row("not a number", "w.txt", "1 0 0 0\n0 1 0 0\n0 0 1 zero\n0 0 0 1\n", "line 3");
    row("scaled", "s.txt", "2 0 0 0\n0 2 0 0\n0 0 2 0\n0 0 0 1\n", "orthonormal");
    row("sheared", "sh.txt", "1 0.01 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n", "orthonormal");
    row("reflection", "r.txt", "1 0 0 0\n0 1 0 0\n0 0 -1 0\n0 0 0 1\n", "determinant");
    row("last row", "l.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0.1 0 1\n", "last row");
    row("projective", "p.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 2\n", "last row");
    row("NaN", "n.txt", "1 0 0 nan\n0 1 0 0\n0 0 1 0\n0 0 0 1\n", "NaN");
    row("json syntax", "j.json", "{\"T_target_source\": [[1, 0, 0, 0], [0, 1, 0, 0]",
        "invalid JSON");
    row("json trailing", "jt.json", "[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1] x",
        "invalid JSON");
    row("json no key", "k.json", "{\"pose\": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}",
        "T_target_source");
    row("json 3x4", "34.json", "{\"transform\": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]}",
        "wrong count");
    row("json strings", "s.json", "[\"1\", 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]",
        "wrong count");
    row("json deep", "d.json", std::string(5000, '[') + std::string(5000, ']'), "nesting");
    row("npy 3x3", "3.npy", npy4x4(M, "(3, 3)"), "4x4");
    row("npy truncated", "t.npy", npy4x4(M).substr(0, 150), "truncated");
  }
  void rejectsBadFiles() {
    QFETCH(QString, name);
    QFETCH(QByteArray, content);
    QFETCH(QString, keyword);
    pare::test::verifyFileError(tempPath(name), content, keyword,
                                [](const fs::path& f) { (void)pare::io::readTransform(f); });
  }

  void rowMajorRejectsNonRigid() {
    const double scaled[16] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1};
    try {
      (void)pare::io::transformFromRowMajor(scaled, "pairs.txt line 4");
      QFAIL("no exception");
    } catch (const pare::InvalidInput& e) {
      QVERIFY2(std::string(e.what()).find("pairs.txt line 4") != std::string::npos, e.what());
      QVERIFY2(std::string(e.what()).find("orthonormal") != std::string::npos, e.what());
    }
    const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    QVERIFY(pare::io::transformFromRowMajor(identity, "x").matrix() == Eigen::Matrix4d::Identity());
  }

  void roundTripsBitExactly() {
    std::mt19937 rng(7);
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> scale(-30.0, 30.0);
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() =
          Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
      T.translation() =
          Eigen::Vector3d(g(rng), std::pow(10.0, scale(rng)), -std::pow(10.0, scale(rng)));
      const fs::path text = tempPath(QString("rt%1.txt").arg(trial));
      const fs::path json = tempPath(QString("rt%1.json").arg(trial));
      pare::io::writeTransformText(text, T);
      pare::io::writeTransformJson(json, T);
      QVERIFY2(bitIdentical(pare::io::readTransform(text).matrix(), T.matrix()),
               qPrintable(QString::number(trial)));
      QVERIFY2(bitIdentical(pare::io::readTransform(json).matrix(), T.matrix()),
               qPrintable(QString::number(trial)));
      QCOMPARE(readAll(text), pare::io::formatTransform(T));
      // writeTransform() picks the format from the extension; all three read back bit-exactly.
      for (const char* ext : {".txt", ".json", ".npy", ".NPY"}) {
        const fs::path file = tempPath(QString("any%1%2").arg(trial).arg(ext));
        pare::io::writeTransform(file, T);
        QVERIFY2(bitIdentical(pare::io::readTransform(file).matrix(), T.matrix()), ext);
      }
    }
  }

  void npyTransformIsWhatNumpyWrites() {
    // numpy.save(f, np.eye(4)): v1.0, header padded to 128 bytes (64-byte alignment), then
    // 16 little-endian doubles.
    const std::string bytes = pare::io::encodeTransform("T.npy", Eigen::Isometry3d::Identity());
    QCOMPARE(int(bytes.size()), 128 + 16 * 8);
    QCOMPARE(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
    QVERIFY(bytes.find("'descr': '<f8', 'fortran_order': False, 'shape': (4, 4), }") !=
            std::string::npos);
    QCOMPARE(bytes[127], '\n');
    double first = 0.0;
    std::memcpy(&first, bytes.data() + 128, sizeof first);
    QCOMPARE(first, 1.0);
  }

  void formatsFourLinesOfSeventeenDigits() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.1, -0.5, 3.0);
    QCOMPARE(pare::io::formatTransform(T), std::string("1 0 0 0.10000000000000001\n"
                                                       "0 1 0 -0.5\n"
                                                       "0 0 1 3\n"
                                                       "0 0 0 1\n"));
    const fs::path json = tempPath("fmt.json");
    pare::io::writeTransformJson(json, T);
    QVERIFY(readAll(json).find("\"T_target_source\": [") != std::string::npos);
    QVERIFY(readAll(json).find("[1, 0, 0, 0.10000000000000001]") != std::string::npos);
    QVERIFY_THROWS_EXCEPTION(pare::IoError,
                             pare::io::writeTransformText(tempPath("no/dir/t.txt"), T));
  }
};

QTEST_APPLESS_MAIN(TestTransformIo)
#include "tst_transform_io.moc"
