#include "editor/views/search_settings_edit.h"

#include <QComboBox>
#include <QFormLayout>
#include <exception>

namespace mg::editor {

SearchSettingsEdit::SearchSettingsEdit(QFormLayout* form, QWidget* parent)
    : QLineEdit(parent), mode_(new QComboBox(parent)) {
  mode_->addItem(tr("match (ours)"), QStringLiteral("match"));
  mode_->addItem(tr("paper (Cao and Kumar)"), QStringLiteral("paper"));
  mode_->setCurrentIndex(mode_->findData(QString::fromUtf8(search_mode_name(kDefaultSearchMode).data())));
  setPlaceholderText(tr("defaults (e.g. start_after_s=0.6 margin=0.7)"));
  setClearButtonEnabled(true);
  follow_mode();
  connect(mode_, &QComboBox::currentIndexChanged, this, &SearchSettingsEdit::follow_mode);
  form->addRow(tr("Search"), mode_);
  form->addRow(tr("Settings"), this);
}

SearchMode SearchSettingsEdit::mode() const {
  return mode_->currentData().toString() == QStringLiteral("paper") ? SearchMode::paper : SearchMode::match;
}

void SearchSettingsEdit::follow_mode() {
  QString rows;
  for (const auto& i : search_setting_info(mode()))
    rows += QStringLiteral("<tr><td><b>%1</b></td><td>%2</td><td>%3</td></tr>")
                .arg(QString::fromStdString(i.key), QString::fromStdString(i.default_text),
                     QString::fromStdString(i.doc).toHtmlEscaped());
  setToolTip(
      tr("<p>Settings of the %1 search, KEY=VALUE separated by spaces ('.' is the decimal point); "
         "empty: the defaults. <code>mgtool settings</code> lists the ranges.</p>"
         "<table><tr><th align=left>key</th><th align=left>default</th><th align=left>meaning</th></tr>%2</table>")
          .arg(QString::fromUtf8(search_mode_name(mode()).data()), rows));
}

bool SearchSettingsEdit::settings(SearchSettings* out, QString* error, const SearchSettings& base) const {
  try {
    *out = parse_search_settings_line(mode(), text().toStdString(), base);
    return true;
  } catch (const std::exception& e) {
    if (error) *error = tr("Search settings: %1").arg(QString::fromUtf8(e.what()));
    return false;
  }
}

void SearchSettingsEdit::set_settings(const SearchSettings& settings) {
  mode_->setCurrentIndex(mode_->findData(QString::fromUtf8(search_mode_name(settings.mode).data())));
  QStringList items;
  for (const auto& kv : search_settings_text(settings)) items << QString::fromStdString(kv);
  setText(items.join(QLatin1Char(' ')));
}

}  // namespace mg::editor
