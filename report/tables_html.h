#pragma once
// The paper-layout tables (metrics/tables.h) as HTML sections for report.html.

#include <string>
#include <vector>

#include "metrics/tables.h"

namespace lipbench {

/// HTML (a fragment for a page): per table a <section class="paper-table"> holding a
/// <table class="results"> in the paper's layout, best values in class "best", the paper's value
/// and the difference in spans of class "paper" and "diff", each cell's trial count and interval
/// as its tooltip. Text is escaped; the fragment is also well-formed XML.
std::string render_html(const std::vector<Table>& tables, const RenderOptions& options = {});

}  // namespace lipbench
