// Point-cloud readers and the PLY writer: real data from ../shared, fixtures in tests/data/io
// (made with PCL 1.13, see tests/data/io/README.md), files the tests write. Malformed, truncated
// and corrupted files: tst_cloud_io_hostile.

#include <pare/error.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/npy.hpp>

#include <QtTest/QtTest>

#include <chrono>
#include <random>

#include "cloud_io_samples.hpp"
#include "test_support.hpp"

using namespace cloud_io_samples;

class TestCloudIo : public pare::test::TempFileTest {
  Q_OBJECT

private Q_SLOTS:
  void initTestCase() { QVERIFY(tempDirValid()); }

  void formatFromExtension_data() {
    QTest::addColumn<QString>("name");
    QTest::addColumn<int>("format");
    QTest::newRow("ply") << "a.ply" << int(pare::io::CloudFormat::Ply);
    QTest::newRow("PLY upper") << "b/A.PLY" << int(pare::io::CloudFormat::Ply);
    QTest::newRow("pcd") << "a.Pcd" << int(pare::io::CloudFormat::Pcd);
    for (const char* e : {"xyz", "txt", "csv", "pts", "TXT"}) {
      QTest::newRow(e) << QString("a.%1").arg(e) << int(pare::io::CloudFormat::Xyz);
    }
    QTest::newRow("npy") << "a.npy" << int(pare::io::CloudFormat::Npy);
    QTest::newRow("bin") << "0000.bin" << int(pare::io::CloudFormat::KittiBin);
    QTest::newRow("obj") << "a.obj" << -1;
    QTest::newRow("none") << "noext" << -1;
  }
  void formatFromExtension() {
    QFETCH(QString, name);
    QFETCH(int, format);
    const fs::path file = name.toStdString();
    if (format >= 0) {
      QCOMPARE(int(pare::io::formatFromExtension(file)), format);
    } else {
      const std::string error = ioErrorOf([&] { (void)pare::io::formatFromExtension(file); });
      QVERIFY2(error.find(name.toStdString()) == 0, error.c_str());
    }
  }

  void readsRedkitchenFragments_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<int>("count");
    QTest::newRow("cloud_bin_0.ply") << "cloud_bin_0.ply" << 258342;
    QTest::newRow("cloud_bin_1.ply (CloudCompare)") << "cloud_bin_1.ply" << 268977;
    QTest::newRow("cloud_bin_4.ply") << "cloud_bin_4.ply" << 313395;
    QTest::newRow("cloud_bin_7.pcd (binary)") << "cloud_bin_7.pcd" << 246311;
  }
  void readsRedkitchenFragments() {
    QFETCH(QString, file);
    QFETCH(int, count);
    const std::string rel = "3dmatch-redkitchen-raw/" + file.toStdString();
    PARE_REQUIRE_SHARED(rel);
    const PointCloud cloud = pare::io::readCloud(pare::test::sharedDir() / rel);
    QCOMPARE(int(cloud.size()), count);
    QVERIFY(!cloud.hasNormals() && !cloud.hasColors() && !cloud.hasIntensity());
    // Reference values read with python3 struct.unpack from the raw bytes.
    if (file == "cloud_bin_1.ply") {
      EXPECT_POINT(cloud.points[0], 0.4620000123977661, 0.2760000228881836, 0.9259999990463257);
      EXPECT_POINT(cloud.points[1000], 0.19800007343292236, 0.17400002479553223,
                   1.0220000743865967);
      EXPECT_POINT(cloud.points[268976], -0.11399996280670166, -1.3199999332427979,
                   3.319999933242798);
    }
    if (file == "cloud_bin_7.pcd") {
      EXPECT_POINT(cloud.points[0], 0.8280000686645508, 0.3359999656677246, 0.6800000071525574);
      EXPECT_POINT(cloud.points[12345], 0.630000114440918, 0.6180000305175781, 0.9559999704360962);
      EXPECT_POINT(cloud.points[246310], 0.1499999761581421, -0.156000018119812,
                   3.1100001335144043);
    }
  }

  void readsStanfordBunnyAscii_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<int>("count");
    const std::pair<const char*, int> scans[] = {
        {"bun000", 40256}, {"bun045", 40097}, {"bun090", 30379}, {"bun180", 40251},
        {"bun270", 31701}, {"bun315", 35336}, {"chin", 37738},   {"ear_back", 32193},
        {"top2", 38298},   {"top3", 36023}};
    for (const auto& [name, count] : scans) QTest::newRow(name) << QString(name) << count;
  }
  void readsStanfordBunnyAscii() {
    QFETCH(QString, file);
    QFETCH(int, count);
    const std::string rel = "stanford-bunny/" + file.toStdString() + ".ply";
    PARE_REQUIRE_SHARED(rel);
    // ascii, CRLF line ends, obj_info lines, a range_grid list element after the vertices.
    const PointCloud cloud = pare::io::readPly(pare::test::sharedDir() / rel);
    QCOMPARE(int(cloud.size()), count);
    if (file == "bun000") {
      EXPECT_POINT(cloud.points[0], -0.06325, 0.0359793, 0.0420873);
      EXPECT_POINT(cloud.points[1], -0.06275, 0.0360343, 0.0425949);
      EXPECT_POINT(cloud.points.back(), -0.018, 0.18794, -0.0197253);
    }
  }

  void readsLidarPlyAndPcdAlike_data() {
    QTest::addColumn<QString>("ply");
    QTest::addColumn<QString>("pcd");
    QTest::addColumn<int>("count");
    QTest::newRow("source") << "small_gicp/source.ply"
                            << "fast_gicp/251371071.pcd" << 69792;
    QTest::newRow("target") << "small_gicp/target.ply"
                            << "fast_gicp/251370668.pcd" << 69088;
  }
  void readsLidarPlyAndPcdAlike() {
    QFETCH(QString, ply);
    QFETCH(QString, pcd);
    QFETCH(int, count);
    PARE_REQUIRE_SHARED("lidar-koide3/" + ply.toStdString());
    const PointCloud a =
        pare::io::readCloud(pare::test::sharedDir() / "lidar-koide3" / ply.toStdString());
    const PointCloud b =
        pare::io::readCloud(pare::test::sharedDir() / "lidar-koide3" / pcd.toStdString());
    QCOMPARE(int(a.size()), count);
    QCOMPARE(int(b.size()), count);
    QVERIFY(a.hasIntensity() && b.hasIntensity());  // scalar_intensity (PLY), intensity (PCD)
    QVERIFY(a.points == b.points);
    QVERIFY(a.intensity == b.intensity);
    if (ply.contains("source")) {
      EXPECT_POINT(a.points[500], 0.11762652546167374, 2.6206159591674805, -0.8185598254203796);
      QCOMPARE(a.intensity[0], 70.0f);
      QCOMPARE(a.intensity[500], 25.0f);
    }
  }

  void readsPclBunny() {
    PARE_REQUIRE_SHARED("pcl-bunny/bun0.pcd");
    const PointCloud bun0 = pare::io::readPcd(pare::test::sharedDir() / "pcl-bunny/bun0.pcd");
    QCOMPARE(int(bun0.size()), 397);
    QVERIFY(bun0.hasNormals());
    EXPECT_POINT(bun0.points[0], 0.0054215998, 0.11349, 0.040748999);
    QCOMPARE(bun0.normals[0].x(), -0.16884723f);
    const PointCloud bun4 = pare::io::readPcd(pare::test::sharedDir() / "pcl-bunny/bun4.pcd");
    QCOMPARE(int(bun4.size()), 361);  // "VERSION .5" header without VIEWPOINT
    EXPECT_POINT(bun4.points[0], 0.053026, 0.11349, 0.077131);
  }

  void readsCarCsv() {
    PARE_REQUIRE_SHARED("libpointmatcher-car/car_cloud400.csv");
    const fs::path folder = pare::test::sharedDir() / "libpointmatcher-car";
    const PointCloud a = pare::io::readXyz(folder / "car_cloud400.csv");  // header x,y,z,nx,ny,nz
    QCOMPARE(int(a.size()), 24989);
    QVERIFY(a.hasNormals());
    EXPECT_POINT(a.points[0], -3.5376, 0.639553, -1.37678);
    QCOMPARE(a.normals[0].z(), 0.982953f);
    EXPECT_POINT(a.points.back(), -0.0559087, 1.29374, 6.64353);
    const PointCloud b = pare::io::readCloud(folder / "car_cloud401.csv");  // no header, spaces
    QCOMPARE(int(b.size()), 25193);
    EXPECT_POINT(b.points[0], 2.6247663, 0.052711742, -1.0169336);
  }

  void readsNpyClouds() {
    PARE_REQUIRE_SHARED("3dmatch-demo-geotr/src.npy");
    const fs::path folder = pare::test::sharedDir() / "3dmatch-demo-geotr";
    const PointCloud src = pare::io::readCloud(folder / "src.npy");
    QCOMPARE(int(src.size()), 15953);
    EXPECT_POINT(src.points[100], 0.37800002098083496, 0.34800004959106445, 0.7039999961853027);
    QCOMPARE(int(pare::io::readNpyCloud(folder / "ref.npy").size()), 18977);
    const pare::io::NpyArray raw = pare::io::readNpy(folder / "src.npy");
    QCOMPARE(raw.shape, (std::vector<std::size_t>{15953, 3}));
    QCOMPARE(raw.data[0], -0.0419999361038208);  // float64 kept exactly
    QCOMPARE(raw.data[3 * 15952 + 2], 2.9779999256134033);
    const pare::io::NpyArray gt = pare::io::readNpy(folder / "gt.npy");
    QCOMPARE(gt.shape, (std::vector<std::size_t>{4, 4}));
    QCOMPARE(gt.data[3], 0.431465304);
  }

  void readsPclMadeFixtures() {
    const fs::path folder = pare::test::testDataDir() / "io";
    const PointCloud a = pare::io::readPcd(folder / "compressed_xyzrgbnormal.pcd");
    QCOMPARE(int(a.size()), 48);
    QVERIFY(a.hasNormals() && a.hasColors() && !a.hasIntensity());
    for (int i = 0; i < 48; ++i) {
      EXPECT_POINT(a.points[i], i * 0.25, -i * 0.5, 1.0 + i);
      QVERIFY(a.colors[i] == (pare::Rgb{std::uint8_t(i * 5 % 256), std::uint8_t(255 - i),
                                        std::uint8_t(i * 3 % 256)}));
      QVERIFY(a.normals[i] == Eigen::Vector3f(i % 2 ? 1.f : 0.f, 0.f, i % 2 ? 0.f : 1.f));
    }
    const PointCloud b = pare::io::readPcd(folder / "compressed_xyzi.pcd");
    QCOMPARE(int(b.size()), 200);
    for (int i = 0; i < 200; ++i) {
      EXPECT_POINT(b.points[i], (i % 10) * 0.25, -(i % 7) * 0.5, 2.0);
      QCOMPARE(b.intensity[i], i * 2.0f);
    }
    const PointCloud c = pare::io::readPcd(folder / "ascii_xyzrgb.pcd");  // rgb as TYPE U
    QCOMPARE(int(c.size()), 10);
    QVERIFY(c.colors[9] == (pare::Rgb{45, 246, 27}));
  }

  void dropsNanOnlyInOrganizedPcd_data() {
    QTest::addColumn<QString>("file");
    QTest::newRow("binary") << "organized_nan.pcd";
    QTest::newRow("ascii") << "organized_nan_ascii.pcd";
    QTest::newRow("binary_compressed") << "organized_nan_compressed.pcd";
  }
  void dropsNanOnlyInOrganizedPcd() {
    QFETCH(QString, file);
    // A 4x3 organized cloud where points 1, 6 and 7 are NaN ("no return").
    const PointCloud cloud =
        pare::io::readPcd(pare::test::testDataDir() / "io" / file.toStdString());
    const std::vector<int> kept = {0, 2, 3, 4, 5, 8, 9, 10, 11};
    QCOMPARE(int(cloud.size()), int(kept.size()));
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const int i = kept[k];
      EXPECT_POINT(cloud.points[k], i * 0.25, -i * 0.5, 1.0 + i);
    }
  }

  void readsHandmadePcdVariants() {
    // rgb packed into a float (TYPE F), a COUNT 4 field to skip, integer coordinates, no VIEWPOINT.
    const std::uint32_t rgb = (12u << 16) | (34u << 8) | 56u;
    float rgbFloat;
    std::memcpy(&rgbFloat, &rgb, 4);
    std::string ascii =
        "VERSION .6\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\n"
        "HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 " +
        QString::number(rgbFloat, 'g', 9).toStdString() + "\n";
    writeBytes(tempPath("float_rgb.pcd"), ascii);
    const PointCloud a = pare::io::readCloud(tempPath("float_rgb.pcd"));
    QVERIFY(a.colors.at(0) == (pare::Rgb{12, 34, 56}));
    std::string bin = pcdHeader("x y z descriptor intensity", "4 2 2 4 4", "I I U F F", "1 1 1 4 1",
                                "2", "1", "binary");
    for (int i = 0; i < 2; ++i) {
      bin += packed<std::int32_t>({-1.0 - i}) + packed<std::int16_t>({2, 3}) +
             packed<float>({9, 9, 9, 9, 0.5 + i});
    }
    writeBytes(tempPath("count4.pcd"), bin);
    const PointCloud b = pare::io::readPcd(tempPath("count4.pcd"));
    QCOMPARE(int(b.size()), 2);
    EXPECT_POINT(b.points[1], -2, 2, 3);
    QCOMPARE(b.intensity[1], 1.5f);
  }

  void readsHandmadePly_data() {
    QTest::addColumn<QString>("encoding");
    QTest::addColumn<bool>("aliases");
    for (const char* e : {"ascii", "binary_little_endian", "binary_big_endian"}) {
      QTest::newRow(e) << QString(e) << false;
      QTest::newRow(qPrintable(QString(e) + " int8..float64 names")) << QString(e) << true;
    }
  }
  void readsHandmadePly() {
    QFETCH(QString, encoding);
    QFETCH(bool, aliases);
    const fs::path file = tempPath("handmade_" + encoding + (aliases ? "_a" : "") + ".ply");
    writeBytes(file, makeTestPly(encoding.toStdString(), aliases));
    const PointCloud cloud = pare::io::readPly(file);
    QCOMPARE(int(cloud.size()), kPlyVertices);
    QVERIFY(cloud.hasNormals() && cloud.hasColors() && cloud.hasIntensity());
    for (int i = 0; i < kPlyVertices; ++i) {
      EXPECT_POINT(cloud.points[i], 0.5 * i, -0.25 * i, i - 2.0);
      QVERIFY(cloud.normals[i] == Eigen::Vector3f(float(i % 2), float(1 - i % 2), 0.f));
      QVERIFY(cloud.colors[i] ==
              (pare::Rgb{std::uint8_t(10 * i), std::uint8_t(20 * i), std::uint8_t(30 * i + 5)}));
      QCOMPARE(cloud.intensity[i], 1.5f * i);
    }
  }

  void readsListsInsideTheVertexElement_data() {
    QTest::addColumn<QString>("encoding");
    for (const char* e : {"ascii", "binary_little_endian", "binary_big_endian"}) {
      QTest::newRow(e) << QString(e);
    }
  }
  void readsListsInsideTheVertexElement() {
    QFETCH(QString, encoding);
    const std::string enc = encoding.toStdString();
    std::string ply = "ply\nformat " + enc +
                      " 1.0\nelement vertex 3\nproperty float x\nproperty list uchar float extra\n"
                      "property float y\nproperty float z\nend_header\n";
    for (int i = 0; i < 3; ++i) {
      putPly(ply, enc, "float", i);
      putPly(ply, enc, "uchar", i);  // lists of 0, 1 and 2 floats
      for (int k = 0; k < i; ++k) putPly(ply, enc, "float", 99);
      putPly(ply, enc, "float", -i);
      putPly(ply, enc, "float", 0.5);
      endItem(ply, enc);
    }
    const fs::path file = tempPath("vertex_lists_" + encoding + ".ply");
    writeBytes(file, ply);
    const PointCloud cloud = pare::io::readPly(file);
    QCOMPARE(int(cloud.size()), 3);
    for (int i = 0; i < 3; ++i) EXPECT_POINT(cloud.points[i], i, -i, 0.5);
  }

  void writePlyRoundTrip_data() {
    QTest::addColumn<bool>("normals");
    QTest::addColumn<bool>("colors");
    QTest::addColumn<bool>("intensity");
    QTest::newRow("xyz") << false << false << false;
    QTest::newRow("all attributes") << true << true << true;
    QTest::newRow("colours only") << false << true << false;
  }
  void writePlyRoundTrip() {
    QFETCH(bool, normals);
    QFETCH(bool, colors);
    QFETCH(bool, intensity);
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(-50.f, 50.f);
    PointCloud cloud;
    for (int i = 0; i < 1000; ++i) {
      cloud.points.emplace_back(u(rng), u(rng), u(rng));
      if (normals) cloud.normals.push_back(Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized());
      if (colors)
        cloud.colors.push_back({std::uint8_t(rng()), std::uint8_t(rng()), std::uint8_t(rng())});
      if (intensity) cloud.intensity.push_back(u(rng));
    }
    const fs::path file = tempPath("roundtrip.ply");
    pare::io::writePly(file, cloud);
    const PointCloud back = pare::io::readCloud(file);
    QVERIFY(back.points == cloud.points);
    QVERIFY(back.normals == cloud.normals);
    QVERIFY(back.colors == cloud.colors);
    QVERIFY(back.intensity == cloud.intensity);
    std::ifstream in(file, std::ios::binary);
    std::string first, second;
    std::getline(in, first);
    std::getline(in, second);
    QCOMPARE(second, std::string("format binary_little_endian 1.0"));
  }

  void writePlyRejectsBadClouds() {
    PointCloud cloud;
    cloud.points = {{1, 2, 3}, {4, 5, 6}};
    cloud.intensity = {1.0f};
    const fs::path file = tempPath("bad.ply");
    QVERIFY_THROWS_EXCEPTION(pare::InvalidInput, pare::io::writePly(file, cloud));
    QVERIFY_THROWS_EXCEPTION(pare::InvalidInput, pare::io::writePly(file, PointCloud{}));
    QVERIFY(!fs::exists(file));
    cloud.intensity.clear();
    const std::string error =
        ioErrorOf([&] { pare::io::writePly(tempPath("missing/dir/x.ply"), cloud); });
    QVERIFY2(error.find("x.ply") != std::string::npos, error.c_str());
  }

  void readsXyzVariants_data() {
    QTest::addColumn<QString>("name");
    QTest::addColumn<QByteArray>("content");
    QTest::addColumn<int>("count");
    QTest::addColumn<QString>("attributes");   // n c i present
    QTest::addColumn<QVector<float>>("last");  // x y z [+ r g b] [+ intensity]
    QTest::newRow("spaces") << "a.xyz" << QByteArray("1 2 3\n4 5 6\n") << 2 << ""
                            << QVector<float>{4, 5, 6};
    QTest::newRow("tabs, no final newline")
        << "a.txt" << QByteArray("1\t2\t3\n4\t 5\t6") << 2 << "" << QVector<float>{4, 5, 6};
    QTest::newRow("commas with spaces") << "a.csv" << QByteArray("1 , 2 ,3\n-4e0, +5, 6.5\n") << 2
                                        << "" << QVector<float>{-4, 5, 6.5f};
    QTest::newRow("semicolons") << "a.csv" << QByteArray("1;2;3;9\n4;5;6;9\n") << 2 << ""
                                << QVector<float>{4, 5, 6};
    QTest::newRow("header reorders")
        << "a.csv" << QByteArray("z,y,x\n3,2,1\n6,5,4\n") << 2 << "" << QVector<float>{4, 5, 6};
    QTest::newRow("header all attributes")
        << "a.txt"
        << QByteArray("X Y Z Nx Ny Nz Red Green Blue Intensity\n1 2 3 0 0 1 10 20 30 0.5\n") << 1
        << "nci" << QVector<float>{1, 2, 3, 10, 20, 30, 0.5f};
    QTest::newRow("quoted header, r g b, i")
        << "a.csv" << QByteArray("\"x\",\"y\",\"z\",\"r\",\"g\",\"b\",\"i\"\n1,2,3,4,5,6,7\n") << 1
        << "ci" << QVector<float>{1, 2, 3, 4, 5, 6, 7};
    QTest::newRow("header without xyz names")
        << "a.csv" << QByteArray("a,b,c,d\n1,2,3,4\n") << 1 << "" << QVector<float>{1, 2, 3};
    QTest::newRow("pts count line")
        << "a.pts" << QByteArray("2\n1 2 3\n4 5 6\n") << 2 << "" << QVector<float>{4, 5, 6};
    QTest::newRow("pts x y z i r g b") << "a.pts" << QByteArray("1\n1 2 3 -500 10 20 30\n") << 1
                                       << "ci" << QVector<float>{1, 2, 3, 10, 20, 30, -500};
    QTest::newRow("comments and blanks")
        << "a.xyz" << QByteArray("# scan\n\n1 2 3\n   \n# end?\n4 5 6\n\n") << 2 << ""
        << QVector<float>{4, 5, 6};
    QTest::newRow("crlf") << "a.xyz" << QByteArray("1 2 3\r\n4 5 6\r\n") << 2 << ""
                          << QVector<float>{4, 5, 6};
  }
  void readsXyzVariants() {
    QFETCH(QString, name);
    QFETCH(QByteArray, content);
    QFETCH(int, count);
    QFETCH(QString, attributes);
    QFETCH(QVector<float>, last);
    const fs::path file = tempPath(name);
    writeBytes(file, content.toStdString());
    const PointCloud cloud = pare::io::readCloud(file);
    QCOMPARE(int(cloud.size()), count);
    QCOMPARE(cloud.hasNormals(), attributes.contains('n'));
    QCOMPARE(cloud.hasColors(), attributes.contains('c'));
    QCOMPARE(cloud.hasIntensity(), attributes.contains('i'));
    EXPECT_POINT(cloud.points.back(), last[0], last[1], last[2]);
    int k = 3;
    if (cloud.hasColors()) {
      QVERIFY(cloud.colors.back() ==
              (pare::Rgb{std::uint8_t(last[3]), std::uint8_t(last[4]), std::uint8_t(last[5])}));
      k = 6;
    }
    if (cloud.hasIntensity()) QCOMPARE(cloud.intensity.back(), last[k]);
  }

  void readsNpyAndKittiVariants() {
    const std::string rows = packed<float>({1, 2, 3, 7, 4, 5, 6, 8});
    writeBytes(tempPath("f4x4.npy"), makeNpy("<f4", "(2, 4)", rows, 2));  // version 2 header
    const PointCloud a = pare::io::readCloud(tempPath("f4x4.npy"));
    QCOMPARE(int(a.size()), 2);
    EXPECT_POINT(a.points[1], 4, 5, 6);
    writeBytes(tempPath("be.npy"), makeNpy(">f8", "(1, 3)", packed<double>({0.1, -2, 3}, true), 3));
    EXPECT_POINT(pare::io::readNpyCloud(tempPath("be.npy")).points[0], 0.1, -2, 3);
    writeBytes(tempPath("i4.npy"), makeNpy("<i4", "(3,)", packed<std::int32_t>({-1, 0, 7})));
    const pare::io::NpyArray v = pare::io::readNpy(tempPath("i4.npy"));
    QCOMPARE(v.shape, std::vector<std::size_t>{3});
    QCOMPARE(v.data, (std::vector<double>{-1, 0, 7}));
    writeBytes(tempPath("scan.bin"), packed<float>({1, 2, 3, 0.25, -4, -5, -6, 0.75}));
    const PointCloud k = pare::io::readCloud(tempPath("scan.bin"));
    QCOMPARE(int(k.size()), 2);
    EXPECT_POINT(k.points[1], -4, -5, -6);
    QCOMPARE(k.intensity, (std::vector<float>{0.25f, 0.75f}));
  }

  void readsLargeClouds();
};

void TestCloudIo::readsLargeClouds() {
  // Whole large files come back complete; the times are printed for the record (speed is
  // measured by benchmarks, not asserted here).
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-10.f, 10.f);
  PointCloud cloud;
  for (int i = 0; i < 300000; ++i) cloud.points.emplace_back(u(rng), u(rng), u(rng));
  const fs::path ply = tempPath("big.ply");
  pare::io::writePly(ply, cloud);
  auto t0 = std::chrono::steady_clock::now();
  const PointCloud back = pare::io::readPly(ply);
  const double plySeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  QCOMPARE(back.size(), cloud.size());
  std::string text;
  text.reserve(40'000'000);
  char line[96];
  for (int i = 0; i < 1000000; ++i) {
    const auto& p = cloud.points[static_cast<std::size_t>(i % 300000)];
    text.append(line, static_cast<std::size_t>(std::snprintf(line, sizeof line, "%.6f %.6f %.6f\n",
                                                             p.x(), p.y(), p.z())));
  }
  writeBytes(tempPath("big.xyz"), text);
  t0 = std::chrono::steady_clock::now();
  const PointCloud xyz = pare::io::readXyz(tempPath("big.xyz"));
  const double xyzSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  QCOMPARE(int(xyz.size()), 1000000);
  qInfo("binary PLY 300k points: %.4f s; ascii XYZ 1M lines: %.3f s", plySeconds, xyzSeconds);
}

QTEST_APPLESS_MAIN(TestCloudIo)
#include "tst_cloud_io.moc"
