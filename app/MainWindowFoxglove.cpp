// View > Serve to Foxglove… and --foxglove: the dialog (widgets/) wired to
// the server, which bridge/ runs in the pipeline's thread.

#include "MainWindow.h"

#include "FoxgloveAddress.h"
#include "FoxgloveDialog.h"
#include "FoxgloveServing.h"
#include "PipelineHost.h"

#include <QAction>
#include <QCoreApplication>
#include <QLabel>
#include <QMenu>
#include <QStatusBar>

#include <cstdio>

namespace reloki {

void MainWindow::createFoxgloveServing(QMenu *viewMenu)
{
    m_foxglove = new FoxgloveServing(
        // The host, not the window: the server is stopped as the window goes.
        [host = &m_pipeline](std::function<void(Pipeline &)> call) { return host->inPipeline(std::move(call)); },
        m_pipeline.state(), QStringLiteral("ReLoki Station %1").arg(QCoreApplication::applicationVersion()), this);
    m_foxgloveDialog = new FoxgloveDialog(
        [](const QString &host) {
            const Result<QHostAddress> address = parseFoxgloveHost(host);
            if (!address)
                return FoxgloveDialog::AddressCheck{QString::fromStdString(address.error()), true};
            return FoxgloveDialog::AddressCheck{FoxgloveAddress{*address, 0}.exposureWarning(), false};
        },
        this);
    connect(m_foxgloveDialog, &FoxgloveDialog::startRequested, this, [this](const QString &host, int port) {
        if (const Result<QHostAddress> address = parseFoxgloveHost(host))
            m_foxglove->start(FoxgloveAddress{*address, static_cast<quint16>(port)});
    });
    connect(m_foxgloveDialog, &FoxgloveDialog::stopRequested, m_foxglove, &FoxgloveServing::stop);
    connect(m_foxglove, &FoxgloveServing::started, m_foxgloveDialog, &FoxgloveDialog::onStarted);
    connect(m_foxglove, &FoxgloveServing::failed, m_foxgloveDialog, &FoxgloveDialog::onFailed);
    connect(m_foxglove, &FoxgloveServing::stopped, m_foxgloveDialog, &FoxgloveDialog::onStopped);
    connect(m_foxglove, &FoxgloveServing::countsChanged, m_foxgloveDialog, &FoxgloveDialog::onCounts);
    // The log says it too; stderr is where a script that started the station reads it.
    connect(m_foxglove, &FoxgloveServing::started, this, [](const QString &, const QString &warning) {
        if (!warning.isEmpty())
            std::fprintf(stderr, "reloki-station: warning: %s\n", qPrintable(warning));
    });
    connect(m_foxglove, &FoxgloveServing::failed, this,
            [](const QString &error) { std::fprintf(stderr, "reloki-station: %s\n", qPrintable(error)); });

    auto *status = new QLabel(this);
    status->setObjectName(QStringLiteral("foxgloveStatus"));
    status->hide();
    statusBar()->addPermanentWidget(status);
    connect(m_foxgloveDialog, &FoxgloveDialog::statusChanged, status, [status](const QString &text) {
        status->setText(text);
        status->setVisible(!text.isEmpty());
    });

    viewMenu->addSeparator();
    QAction *serve = viewMenu->addAction(tr("Serve to &Foxglove…"), this, [this] {
        m_foxgloveDialog->show();
        m_foxgloveDialog->raise();
        m_foxgloveDialog->activateWindow();
    });
    serve->setObjectName(QStringLiteral("serveFoxgloveAction"));
    serve->setStatusTip(tr("Serve the boards live to Foxglove over the Foxglove WebSocket protocol"));

    if (m_options.foxglove) {
        m_foxgloveDialog->setAddress(m_options.foxglove->address.toString(), m_options.foxglove->port);
        m_foxglove->start(*m_options.foxglove);
    }
}

} // namespace reloki
