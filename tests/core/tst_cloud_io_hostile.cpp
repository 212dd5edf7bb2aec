// Bad cloud files: each malformed, missing, truncated or corrupted input gives an IoError that
// names the file and the problem, never a crash or a half-read cloud.

#include <pare/error.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/npy.hpp>

#include <QtTest/QtTest>

#include <random>

#include "cloud_io_samples.hpp"
#include "test_support.hpp"

using namespace cloud_io_samples;

class TestCloudIoHostile : public pare::test::TempFileTest {
  Q_OBJECT

private Q_SLOTS:
  void initTestCase() { QVERIFY(tempDirValid()); }

  void rejectsMalformedFiles_data();
  void rejectsMalformedFiles() {
    QFETCH(QString, name);
    QFETCH(QByteArray, content);
    QFETCH(QString, keyword);
    pare::test::verifyFileError(tempPath(name), content, keyword,
                                [](const fs::path& f) { (void)pare::io::readCloud(f); });
  }

  void directoryIsNamedAsSuch() {
    // With or without an extension, a folder given as a cloud says so (not "no extension").
    for (const char* name : {"adir", "bdir.ply"}) {
      const fs::path folder = tempPath(name);
      fs::create_directories(folder);
      const std::string error = ioErrorOf([&] { (void)pare::io::readCloud(folder); });
      QVERIFY2(error.find("is a directory") != std::string::npos, error.c_str());
    }
  }

  void survivesTruncationAndCorruption();
};

void TestCloudIoHostile::rejectsMalformedFiles_data() {
  QTest::addColumn<QString>("name");
  QTest::addColumn<QByteArray>("content");  // null: do not create the file
  QTest::addColumn<QString>("keyword");
  const auto row = [](const char* tag, const char* name, const std::string& bytes,
                      const char* keyword) {
    QTest::newRow(tag) << QString(name) << QByteArray::fromStdString(bytes) << QString(keyword);
  };
  QTest::newRow("missing file") << "nothere.ply" << QByteArray() << "not found";
  QTest::newRow("unknown extension")
      << "cloud.obj" << QByteArray("v 1 2 3\n") << "unknown cloud format";
  const std::string asciiHead =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\nend_header\n";
  row("ply empty", "e.ply", "", "empty");
  row("ply wrong magic", "m.ply", "plx\nformat ascii 1.0\n", "not a PLY");
  row("ply no end_header", "h.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
      "end_header");
  row("ply unknown format", "f.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n",
      "unknown format");
  row("ply unknown type", "t.ply",
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n",
      "unknown property type");
  row("ply unknown keyword", "k.ply", "ply\nformat ascii 1.0\nbanana 3\nend_header\n",
      "unknown keyword");
  row("ply no vertex element", "v.ply", "ply\nformat ascii 1.0\nelement face 0\nend_header\n",
      "no vertex element");
  row("ply no z", "z.ply",
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 "
      "2\n",
      "no x, y and z");
  row("ply zero vertices", "0.ply", plyBinaryXyz("0", 0), "no points");
  row("ply ascii fewer rows", "r.ply", asciiHead + "1 2 3\n4 5 6\n", "truncated");
  row("ply ascii bad number", "n.ply", asciiHead + "1 2 3\n4 5 six\n7 8 9\n", "line 9");
  row("ply ascii short row", "s.ply", asciiHead + "1 2 3\n4 5\n7 8 9\n", "too few values");
  row("ply ascii long row", "l.ply", asciiHead + "1 2 3\n4 5 6 7\n7 8 9\n", "found 4");
  row("ply ascii NaN", "nan.ply", asciiHead + "1 2 3\nnan 5 6\n7 8 9\n", "point 1");
  row("ply ascii Inf", "inf.ply", asciiHead + "1 2 3\n4 5 6\n7 8 -inf\n", "non-finite");
  row("ply binary truncated", "bt.ply", plyBinaryXyz("10", 5), "truncated");
  row("ply binary huge count", "bh.ply", plyBinaryXyz("4000000000000", 1), "truncated");
  std::string lie =
      "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int idx\n" +
      QString::fromStdString(kPlyXyzBinaryHeader).arg(1).toStdString().substr(36);
  row("ply list count overruns", "bl.ply", lie + "\xC8" + packed<std::int32_t>({0, 1}),
      "truncated");
  row("ply binary NaN", "bn.ply", plyBinaryXyz("2", 1) + packed<float>({0, std::nan(""), 0}),
      "point 1");
  row("pcd empty", "e.pcd", "", "empty");
  row("pcd garbage", "g.pcd", "\x89PNG\r\n\x1a\n\x01\x02", "not a PCD");
  row("pcd no DATA", "d.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n",
      "DATA");
  row("pcd SIZE/TYPE mismatch", "s.pcd",
      pcdHeader("x y z", "4 4", "F F F", "1 1 1", "1", "1", "ascii") + "1 2 3\n",
      "different lengths");
  row("pcd bad type", "bt.pcd",
      pcdHeader("x y z", "4 4 3", "F F F", "1 1 1", "1", "1", "ascii") + "1 2 3\n", "unsupported");
  row("pcd no x", "nx.pcd",
      pcdHeader("a y z", "4 4 4", "F F F", "1 1 1", "1", "1", "ascii") + "1 2 3\n",
      "no x, y and z");
  row("pcd POINTS lies", "p.pcd",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n",
      "differs");
  row("pcd unknown DATA", "u.pcd", pcdXyz("1", "binary_zstd"), "unsupported");
  row("pcd binary truncated", "b.pcd", pcdXyz("10", "binary") + packed<float>({1, 2, 3}),
      "truncated");
  row("pcd huge POINTS", "h.pcd", pcdXyz("900000000000", "binary") + packed<float>({1, 2, 3}),
      "truncated");
  row("pcd ascii fewer rows", "a.pcd", pcdXyz("3", "ascii") + "1 2 3\n4 5 6\n", "truncated");
  row("pcd ascii NaN unorganized", "an.pcd", pcdXyz("2", "ascii") + "1 2 3\nnan nan nan\n",
      "point 1");
  row("pcd compressed corrupt", "c.pcd",
      pcdXyz("2", "binary_compressed") + packed<std::uint32_t>({5, 24}) + "\xFF\xFF\xFF\xFF\xFF",
      "corrupt");
  row("pcd compressed size lies", "cs.pcd",
      pcdXyz("2", "binary_compressed") + packed<std::uint32_t>({2, 999}) + std::string(2, '\x01'),
      "corrupt");
  row("pcd compressed truncated", "ct.pcd",
      pcdXyz("2", "binary_compressed") + packed<std::uint32_t>({100, 24}) + std::string(2, '\x01'),
      "truncated");
  row("xyz empty", "e.xyz", "", "empty");
  row("xyz only comments", "c.xyz", "# nothing\n\n", "no points");
  row("xyz column count changes", "cc.xyz", "1 2 3\n4 5 6\n7 8\n", "line 3");
  row("xyz delimiter mix", "dm.csv", "1,2,3\n4;5;6\n", "line 2");
  row("xyz two columns", "two.txt", "1 2\n3 4\n", "at least 3 columns");
  row("xyz NaN", "nan.xyz", "1 2 3\n4 nan 6\n", "point 1");
  row("xyz binary garbage", "g.xyz", std::string("1 2 3\n\x01\x02\xff 5 6\n"), "not a number");
  row("npy bad magic", "m.npy", "\x93NUMPZ\x01\x00\x10\x00{}", "bad magic");
  row("npy fortran order", "f.npy", makeNpy("<f8", "(1, 3)", packed<double>({1, 2, 3}), 1, "True"),
      "Fortran");
  row("npy truncated", "t.npy", makeNpy("<f8", "(2, 3)", packed<double>({1, 2, 3})), "truncated");
  row("npy huge shape", "h.npy", makeNpy("<f8", "(100000000000, 3)", packed<double>({1, 2, 3})),
      "truncated");
  row("npy dtype", "d.npy", makeNpy("<c16", "(1, 3)", std::string(48, '\0')), "dtype");
  row("npy 3-D", "3.npy", makeNpy("<f4", "(1, 1, 3)", packed<float>({1, 2, 3})), "dimensions");
  row("npy int32 cloud", "i4c.npy", makeNpy("<i4", "(1, 3)", packed<std::int32_t>({-41, 342, 649})),
      "integer coordinates");
  row("npy N x 2", "n2.npy", makeNpy("<f4", "(2, 2)", packed<float>({1, 2, 3, 4})), "N x 3");
  row("npy NaN", "nan.npy", makeNpy("<f4", "(2, 3)", packed<float>({1, 2, 3, 4, 5, INFINITY})),
      "point 1");
  row("kitti size", "k.bin", packed<float>({1, 2, 3, 4}) + "x", "multiple of 16");
  row("kitti empty", "e.bin", "", "empty");
  row("kitti NaN", "n.bin", packed<float>({1, 2, NAN, 4}), "point 0");
}

void TestCloudIoHostile::survivesTruncationAndCorruption() {
  // Every prefix and many corrupted copies of valid files: each read succeeds or throws IoError.
  std::vector<std::pair<std::string, std::string>> inputs;
  for (const char* e : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    inputs.emplace_back("f.ply", makeTestPly(e, false));
  }
  for (const char* f : {"compressed_xyzrgbnormal.pcd", "compressed_xyzi.pcd", "ascii_xyzrgb.pcd"}) {
    std::ifstream in(pare::test::testDataDir() / "io" / f, std::ios::binary);
    inputs.emplace_back("f.pcd", std::string(std::istreambuf_iterator<char>(in), {}));
  }
  inputs.emplace_back("f.npy",
                      makeNpy("<f4", "(3, 3)", packed<float>({1, 2, 3, 4, 5, 6, 7, 8, 9})));
  inputs.emplace_back("f.csv", "x,y,z,r,g,b\n1,2,3,4,5,6\n7,8,9,1,2,3\n");
  std::mt19937 rng(1234);
  int reads = 0;
  for (const auto& [name, bytes] : inputs) {
    const auto check = [&](const std::string& content) {
      // A fresh name each time: truncating an existing file is slow on some file systems.
      const fs::path file =
          tempPath(QString("fuzz_%1_%2").arg(reads).arg(QString::fromStdString(name)));
      writeBytes(file, content);
      const struct Remove {
        fs::path path;
        ~Remove() { fs::remove(path); }
      } cleanup{file};
      const std::string error = ioErrorOf([&] {
        const PointCloud c = pare::io::readCloud(file);
        if (!c.consistencyProblem().empty() || c.firstNonFinitePoint() >= 0)
          throw std::logic_error("bad cloud");
      });
      ++reads;
      return error.rfind("WRONG", 0) != 0;
    };
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      QVERIFY2(check(bytes.substr(0, n)), qPrintable(QString::number(n)));
    }
    for (int trial = 0; trial < 300; ++trial) {
      std::string mutated = bytes;
      for (int k = 0; k < 1 + trial % 4; ++k)
        mutated[rng() % mutated.size()] = static_cast<char>(rng());
      QVERIFY2(check(mutated),
               qPrintable(QString::fromStdString(name + " trial " + std::to_string(trial))));
    }
  }
  qInfo("%d reads of truncated or corrupted files", reads);
}

QTEST_APPLESS_MAIN(TestCloudIoHostile)
#include "tst_cloud_io_hostile.moc"
