#include "SerialPortCatalog.h"

#include <QDir>
#include <QFileInfo>
#include <QFile>
#include <QTemporaryDir>

#include <gtest/gtest.h>

using namespace reloki;

TEST(SerialPortCatalog, NamesEachDeviceByItsStableLink)
{
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    QDir(dir.path()).mkpath(QStringLiteral("by-id"));
    const QString device = dir.filePath(QStringLiteral("ttyACM0"));
    QFile file(device);
    ASSERT_TRUE(file.open(QIODevice::WriteOnly));
    file.close();
    const QString link = dir.filePath(QStringLiteral("by-id/usb-ReLoki_Board_RLK0003-if00"));
    ASSERT_TRUE(QFile::link(QStringLiteral("../ttyACM0"), link));
    // A dangling link names no device.
    ASSERT_TRUE(QFile::link(QStringLiteral("../ttyACM9"), dir.filePath(QStringLiteral("by-id/usb-gone-if00"))));

    const QHash<QString, QString> links = serialLinksByDevice(dir.filePath(QStringLiteral("by-id")));
    ASSERT_EQ(links.size(), 1);
    EXPECT_EQ(links.value(QFileInfo(device).canonicalFilePath()).toStdString(), link.toStdString());
}

TEST(SerialPortCatalog, NoFolderNoLinks)
{
    EXPECT_TRUE(serialLinksByDevice(QStringLiteral("/nonexistent/by-id")).isEmpty());
}
