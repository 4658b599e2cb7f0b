#include "FoxgloveDialog.h"

#include <QDialogButtonBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

namespace reloki {

FoxgloveDialog::FoxgloveDialog(CheckAddress check, QWidget *parent) : QDialog(parent), m_check(std::move(check))
{
    setObjectName(QStringLiteral("foxgloveDialog"));
    setWindowTitle(tr("Serve to Foxglove"));

    auto *intro = new QLabel(tr("Serve the boards live to Foxglove (or Lichtblick) over the Foxglove WebSocket "
                                "protocol: each board's neighbours in 3D, its estimates, phases, health and log. "
                                "In Foxglove, open a connection to the address shown."),
                             this);
    intro->setWordWrap(true);

    m_address = new QLineEdit(QStringLiteral("127.0.0.1"), this);
    m_address->setObjectName(QStringLiteral("foxgloveAddress"));
    m_address->setToolTip(tr("The address to listen on: 127.0.0.1 serves this computer alone; 0.0.0.0 serves every "
                             "network this computer is on"));
    m_port = new QSpinBox(this);
    m_port->setObjectName(QStringLiteral("foxglovePort"));
    m_port->setRange(1, 65535);
    m_port->setValue(kDefaultPort);
    auto *form = new QFormLayout;
    form->addRow(tr("&Address:"), m_address);
    form->addRow(tr("&Port:"), m_port);

    m_warning = new QLabel(this);
    m_warning->setObjectName(QStringLiteral("foxgloveWarning"));
    m_warning->setWordWrap(true);
    m_warning->hide();

    m_start = new QPushButton(tr("&Start"), this);
    m_start->setObjectName(QStringLiteral("foxgloveStart"));
    m_stop = new QPushButton(tr("S&top"), this);
    m_stop->setObjectName(QStringLiteral("foxgloveStop"));
    auto *buttons = new QHBoxLayout;
    buttons->addWidget(m_start);
    buttons->addWidget(m_stop);
    buttons->addStretch(1);

    m_state = new QLabel(tr("Not serving."), this);
    m_state->setObjectName(QStringLiteral("foxgloveState"));
    m_state->setWordWrap(true);
    m_state->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_clientsLabel = new QLabel(this);
    m_clientsLabel->setObjectName(QStringLiteral("foxgloveClients"));
    m_droppedLabel = new QLabel(this);
    m_droppedLabel->setObjectName(QStringLiteral("foxgloveDropped"));
    m_droppedLabel->setToolTip(tr("Messages not sent to a client that read too slowly (it is told how many)"));
    auto *counts = new QFormLayout;
    counts->addRow(tr("Clients connected:"), m_clientsLabel);
    counts->addRow(tr("Messages dropped:"), m_droppedLabel);

    auto *close = new QDialogButtonBox(QDialogButtonBox::Close, this);
    connect(close, &QDialogButtonBox::rejected, this, &QDialog::reject);

    auto *layout = new QVBoxLayout(this);
    layout->addWidget(intro);
    layout->addLayout(form);
    layout->addWidget(m_warning);
    layout->addLayout(buttons);
    layout->addWidget(m_state);
    layout->addLayout(counts);
    layout->addStretch(1);
    layout->addWidget(close);

    connect(m_address, &QLineEdit::textChanged, this, &FoxgloveDialog::checkAddress);
    connect(m_start, &QPushButton::clicked, this, [this] {
        m_state->setText(tr("Starting…"));
        emit startRequested(address(), port());
    });
    connect(m_stop, &QPushButton::clicked, this, &FoxgloveDialog::stopRequested);
    checkAddress();
    setServing(false);
    showCounts();
}

QString FoxgloveDialog::address() const { return m_address->text().trimmed(); }

int FoxgloveDialog::port() const { return m_port->value(); }

void FoxgloveDialog::setAddress(const QString &address, int port)
{
    m_address->setText(address);
    m_port->setValue(port);
}

QString FoxgloveDialog::statusText(const QString &url, int clients)
{
    const QString count = clients == 1 ? tr("1 client") : tr("%1 clients").arg(clients);
    return tr("Serving Foxglove on %1 · %2").arg(url, count);
}

void FoxgloveDialog::onStarted(const QString &url, const QString &warning)
{
    Q_UNUSED(warning); // the address's own warning is shown as it is typed
    m_url = url;
    m_clients = 0;
    m_dropped = 0;
    setServing(true);
    m_state->setText(tr("Serving on %1.").arg(url));
    showCounts();
}

void FoxgloveDialog::onFailed(const QString &error)
{
    setServing(false);
    m_state->setText(error);
}

void FoxgloveDialog::onStopped()
{
    setServing(false);
    m_state->setText(tr("Not serving."));
}

void FoxgloveDialog::onCounts(int clients, quint64 dropped)
{
    m_clients = clients;
    m_dropped = dropped;
    showCounts();
}

void FoxgloveDialog::checkAddress()
{
    const AddressCheck check = m_check ? m_check(address()) : AddressCheck{};
    m_warning->setText(check.text);
    m_warning->setVisible(!check.text.isEmpty());
    m_warning->setStyleSheet(check.problem ? QStringLiteral("color: #b00020;") : QStringLiteral("color: #8a5a00;"));
    m_start->setEnabled(!m_serving && !check.problem);
}

void FoxgloveDialog::setServing(bool serving)
{
    m_serving = serving;
    m_address->setEnabled(!serving);
    m_port->setEnabled(!serving);
    m_stop->setEnabled(serving);
    checkAddress();
    if (!serving)
        m_url.clear();
    emit statusChanged(serving ? statusText(m_url, m_clients) : QString());
}

void FoxgloveDialog::showCounts()
{
    m_clientsLabel->setText(QString::number(m_clients));
    m_droppedLabel->setText(QString::number(m_dropped));
    if (m_serving)
        emit statusChanged(statusText(m_url, m_clients));
}

} // namespace reloki
