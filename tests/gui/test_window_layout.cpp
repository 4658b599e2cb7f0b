// WindowLayout: the window's part of a layout (format, geometry, dock
// state, every view's settings), its file written whole and read bounded,
// and a geometry larger than the screen kept within it.

#include "WindowLayout.h"

#include <QDockWidget>
#include <QFile>
#include <QLabel>
#include <QMainWindow>
#include <QScreen>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>

using namespace reloki;

namespace {

constexpr int kFormat = 3;
constexpr int kStateVersion = 7;

struct Window {
    Window() : layout(window, kFormat, kStateVersion)
    {
        auto *dock = new QDockWidget(QStringLiteral("Dock"), &window);
        dock->setObjectName(QStringLiteral("dock"));
        dock->setWidget(new QLabel(QStringLiteral("view"), dock));
        window.addDockWidget(Qt::LeftDockWidgetArea, dock);
        window.setCentralWidget(new QLabel(QStringLiteral("centre"), &window));
        layout.addView({QStringLiteral("view"), [this] { return viewSettings; },
                        [this](const QVariantMap &settings) { restored = settings; }});
    }

    QMainWindow window;
    WindowLayout layout;
    QVariantMap viewSettings{{QStringLiteral("windowSeconds"), 12.5}};
    QVariantMap restored;
};

} // namespace

class TestWindowLayout : public QObject {
    Q_OBJECT
private slots:
    void init() { QVERIFY(m_dir.isValid()); }

    void aSavedLayoutRestoresTheWindowAndEveryView()
    {
        const QString path = m_dir.filePath(QStringLiteral("layout.ini"));
        Window source;
        source.window.resize(640, 480);
        QString error;
        QVERIFY2(WindowLayout::saveFile(
                     path,
                     [&source](QSettings &settings) {
                         source.layout.saveWindow(settings);
                         settings.setValue(QStringLiteral("scene/own"), 1);
                         source.layout.saveViews(settings);
                     },
                     &error),
                 qPrintable(error));

        Window target;
        QVERIFY2(WindowLayout::loadFile(
                     path,
                     [&target](const QSettings &settings, QString *reason) {
                         return target.layout.checkFormat(settings, reason) &&
                                target.layout.restoreWindow(settings, reason);
                     },
                     &error),
                 qPrintable(error));
        QCOMPARE(target.window.size(), QSize(640, 480));
        const QSettings settings(path, QSettings::IniFormat);
        QCOMPARE(settings.value(QStringLiteral("layout/format")).toInt(), kFormat);
        QCOMPARE(settings.value(QStringLiteral("scene/own")).toInt(), 1);
        target.layout.restoreViews(settings);
        QCOMPARE(target.restored.value(QStringLiteral("windowSeconds")).toDouble(), 12.5);
    }

    void aLayoutOfAnotherFormatIsRefusedAndChangesNothing()
    {
        const QString path = m_dir.filePath(QStringLiteral("other.ini"));
        {
            QSettings settings(path, QSettings::IniFormat);
            settings.setValue(QStringLiteral("layout/format"), kFormat + 1);
        }
        Window window;
        QString error;
        QVERIFY(!window.layout.checkFormat(QSettings(path, QSettings::IniFormat), &error));
        QVERIFY2(error.contains(QStringLiteral("is not the supported 3")), qPrintable(error));

        const QString empty = m_dir.filePath(QStringLiteral("empty.ini"));
        QVERIFY(!window.layout.checkFormat(QSettings(empty, QSettings::IniFormat), &error));
        QCOMPARE(error, QStringLiteral("it holds no station layout"));
    }

    void aBadPanelStateOrGeometryIsRefused()
    {
        const QString path = m_dir.filePath(QStringLiteral("bad.ini"));
        {
            QSettings settings(path, QSettings::IniFormat);
            settings.setValue(QStringLiteral("layout/format"), kFormat);
            settings.setValue(QStringLiteral("window/geometry"), QByteArray("not a geometry"));
        }
        Window window;
        QString error;
        QVERIFY(!window.layout.restoreWindow(QSettings(path, QSettings::IniFormat), &error));
        QCOMPARE(error, QStringLiteral("its window geometry is not valid"));
        {
            QSettings settings(path, QSettings::IniFormat);
            settings.setValue(QStringLiteral("window/state"), QByteArray("not a state"));
        }
        QVERIFY(!window.layout.restoreWindow(QSettings(path, QSettings::IniFormat), &error));
        QCOMPARE(error, QStringLiteral("its panel layout is not valid for this version"));
    }

    void aMissingOrOversizedFileIsRefusedBeforeItIsRead()
    {
        bool read = false;
        const auto restore = [&read](const QSettings &, QString *) { return read = true; };
        QString error;
        QVERIFY(!WindowLayout::loadFile(m_dir.filePath(QStringLiteral("missing.ini")), restore, &error));
        QVERIFY2(error.contains(QStringLiteral("does not exist")), qPrintable(error));

        const QString large = m_dir.filePath(QStringLiteral("large.ini"));
        QFile file(large);
        QVERIFY(file.open(QIODevice::WriteOnly));
        QVERIFY(file.resize((1 << 20) + 1));
        file.close();
        QVERIFY(!WindowLayout::loadFile(large, restore, &error));
        QVERIFY2(error.contains(QStringLiteral("larger than the")), qPrintable(error));
        QVERIFY(!read);
    }

    void aGeometryBeyondTheScreenIsKeptWithinIt()
    {
        QWidget huge;
        huge.setGeometry(0, 0, 100'000, 100'000);
        const QByteArray geometry = huge.saveGeometry();
        QWidget window;
        QVERIFY(WindowLayout::restoreGeometryWithinScreen(window, geometry));
        if (!window.screen() || window.screen()->availableGeometry().isEmpty())
            QSKIP("no screen geometry to keep the window within");
        const QRect available = window.screen()->availableGeometry();
        QVERIFY(window.width() <= available.width());
        QVERIFY(window.height() <= available.height());
        QVERIFY(!WindowLayout::restoreGeometryWithinScreen(window, QByteArray("junk")));
    }

private:
    QTemporaryDir m_dir;
};

QTEST_MAIN(TestWindowLayout)
#include "test_window_layout.moc"
