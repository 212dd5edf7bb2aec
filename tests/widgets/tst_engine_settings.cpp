// Which PARE-Net model file the workbench loads for its engine settings: the bundled model of the
// chosen config, the other indoor model when only that one is bundled, never an indoor model for
// KITTI; an explicit file or "random" as given.

#include <pare/resources.hpp>
#include <pare/widgets/engine_settings.hpp>

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include "test_support.hpp"

class TestEngineSettings : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void init();
  void cleanup();
  void modelFileFollowsTheBundledModels();

private:
  std::unique_ptr<QTemporaryDir> resources_;
};

namespace {

void touch(const QString& file) {
  QFile f(file);
  QVERIFY(f.open(QIODevice::WriteOnly));
}

pare::EngineSettings settingsFor(const char* config, const char* weights = "") {
  pare::EngineSettings s;
  pare::ui::engineCatalogue().set(s, "parenet", "config", std::string(config));
  pare::ui::engineCatalogue().set(s, "parenet", "weights", std::string(weights));
  return s;
}

}  // namespace

void TestEngineSettings::init() {
  resources_ = std::make_unique<QTemporaryDir>();
  QVERIFY(QDir(resources_->path()).mkpath("models"));
  qputenv("PARE_RESOURCES", resources_->path().toUtf8());
}

void TestEngineSettings::cleanup() { qunsetenv("PARE_RESOURCES"); }

void TestEngineSettings::modelFileFollowsTheBundledModels() {
  using pare::ui::parenetModelFile;
  const std::filesystem::path models = resources_->filePath("models").toStdString();
  QVERIFY(parenetModelFile(settingsFor("3dmatch")).empty());  // nothing bundled
  QCOMPARE(pare::ui::engineCatalogue().defaultEngine({}), std::string("fpfh"));

  touch(resources_->filePath("models/parenet-3dmatch-5cm.pt"));
  QCOMPARE(parenetModelFile(settingsFor("3dmatch")), models / "parenet-3dmatch-5cm.pt");
  QCOMPARE(parenetModelFile(settingsFor("3dmatch-5cm")), models / "parenet-3dmatch-5cm.pt");
  QVERIFY(parenetModelFile(settingsFor("kitti")).empty());  // an indoor model is no LiDAR model
  QCOMPARE(pare::ui::engineCatalogue().defaultEngine({}),
           std::string(pare::kBundledModelIsDefault ? "auto" : "fpfh"));

  touch(resources_->filePath("models/parenet-3dmatch.pt"));
  QCOMPARE(parenetModelFile(settingsFor("3dmatch")), models / "parenet-3dmatch.pt");
  QCOMPARE(parenetModelFile(settingsFor("3dmatch-5cm")), models / "parenet-3dmatch-5cm.pt");

  QCOMPARE(parenetModelFile(settingsFor("3dmatch", "/elsewhere/m.pt")),
           std::filesystem::path("/elsewhere/m.pt"));
  QVERIFY(parenetModelFile(settingsFor("3dmatch", "random")).empty());
}

QTEST_APPLESS_MAIN(TestEngineSettings)
#include "tst_engine_settings.moc"
