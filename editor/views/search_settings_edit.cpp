#include "editor/views/search_settings_edit.h"

#include <QComboBox>
#include <QFormLayout>
#include <QRegularExpression>
#include <exception>

namespace mg::editor {

SearchSettingsEdit::SearchSettingsEdit(QFormLayout* form, QWidget* parent) : QLineEdit(parent), mode_(new QComboBox(parent)) {
  mode_->addItem(tr("match (ours)"), QStringLiteral("match"));
  mode_->addItem(tr("paper (Cao and Kumar)"), QStringLiteral("paper"));
  setPlaceholderText(tr("defaults (e.g. start_after_s=0.6 margin=0.7)"));
  setClearButtonEnabled(true);
  follow_mode();
  connect(mode_, &QComboBox::currentIndexChanged, this, &SearchSettingsEdit::follow_mode);
  form->addRow(tr("Search"), mode_);
  form->addRow(tr("Settings"), this);
}

QString SearchSettingsEdit::mode() const { return mode_->currentData().toString(); }

void SearchSettingsEdit::follow_mode() {
  QStringList keys;
  for (const auto& k : search_setting_keys(mode().toStdString())) keys << QString::fromStdString(k);
  setToolTip(tr("Settings of the %1 search, KEY=VALUE separated by spaces: %2 (docs/evaluation-protocol.md)")
                 .arg(mode(), keys.join(QStringLiteral(", "))));
}

bool SearchSettingsEdit::settings(SearchSettings* out, QString* error) const {
  std::vector<std::string> pairs;
  for (const QString& p : text().split(QRegularExpression(QStringLiteral("[\\s;]+")), Qt::SkipEmptyParts)) pairs.push_back(p.toStdString());
  try {
    SearchSettings s = parse_search_settings(pairs);
    check_search_settings(mode().toStdString(), s);
    *out = std::move(s);
    return true;
  } catch (const std::exception& e) {
    if (error) *error = tr("Search settings: %1").arg(QString::fromUtf8(e.what()));
    return false;
  }
}

}  // namespace mg::editor
