#include "editor/views/search_settings_edit.h"

#include <QRegularExpression>

#include <exception>

namespace mg::editor {

SearchSettingsEdit::SearchSettingsEdit(QWidget* parent) : QLineEdit(parent) {
  setPlaceholderText(tr("defaults (e.g. margin=0.6 hold=20 fit=0.5)"));
  setClearButtonEnabled(true);
}

void SearchSettingsEdit::set_mode(const QString& mode) {
  QStringList keys;
  try {
    for (const auto& k : search_setting_keys(mode.toStdString())) keys << QString::fromStdString(k);
  } catch (const std::exception&) {
  }
  setToolTip(tr("Settings of the %1 search, KEY=VALUE separated by spaces: %2 (docs/evaluation-protocol.md)")
                 .arg(mode, keys.join(QStringLiteral(", "))));
}

bool SearchSettingsEdit::settings(const QString& mode, SearchSettings* out, QString* error) const {
  std::vector<std::string> pairs;
  for (const QString& p : text().split(QRegularExpression(QStringLiteral("[\\s;]+")), Qt::SkipEmptyParts)) pairs.push_back(p.toStdString());
  try {
    SearchSettings s = parse_search_settings(pairs);
    check_search_settings(mode.toStdString(), s);
    *out = std::move(s);
    return true;
  } catch (const std::exception& e) {
    if (error) *error = tr("Search settings: %1").arg(QString::fromUtf8(e.what()));
    return false;
  }
}

}  // namespace mg::editor
