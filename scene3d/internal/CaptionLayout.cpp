#include "CaptionLayout.h"

#include <vtkCoordinate.h>
#include <vtkStdString.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace reloki {

namespace {

constexpr double kMarginPx = 8.0;
constexpr double kGapPx = 4.0;

struct Size {
    int width = 0;
    int height = 0;
};

Size measure(vtkTextProperty *property, const std::string &text, int dpi)
{
    int box[4] = {0, 0, 0, 0};
    if (text.empty() || !vtkTextRenderer::GetInstance()->GetBoundingBox(property, vtkStdString(text), box, dpi))
        return {};
    return {box[1] - box[0] + 1, box[3] - box[2] + 1};
}

/// `text` with its lines broken at spaces so that each fits `maxWidth`
/// (a single word wider than that stays whole).
std::string wrap(vtkTextProperty *property, const std::string &text, int maxWidth, int dpi)
{
    std::string wrapped;
    std::istringstream lines(text);
    std::string line;
    bool firstLine = true;
    while (std::getline(lines, line)) {
        if (!firstLine)
            wrapped += '\n';
        firstLine = false;
        std::istringstream words(line);
        std::string word;
        std::string current;
        while (words >> word) {
            const std::string candidate = current.empty() ? word : current + ' ' + word;
            if (current.empty() || measure(property, candidate, dpi).width <= maxWidth) {
                current = candidate;
            } else {
                wrapped += current + '\n';
                current = word;
            }
        }
        wrapped += current;
    }
    return wrapped;
}

} // namespace

void CaptionLayout::add(vtkTextActor *caption, Corner corner)
{
    caption->GetPositionCoordinate()->SetCoordinateSystemToDisplay();
    vtkTextProperty *text = caption->GetTextProperty();
    switch (corner) {
    case Corner::TopLeft:
        text->SetJustificationToLeft();
        text->SetVerticalJustificationToTop();
        break;
    case Corner::TopRight:
        text->SetJustificationToRight();
        text->SetVerticalJustificationToTop();
        break;
    case Corner::BottomLeft:
        text->SetJustificationToLeft();
        text->SetVerticalJustificationToBottom();
        break;
    }
    Entry entry;
    entry.actor = caption;
    entry.corner = corner;
    m_entries.push_back(entry);
}

bool CaptionLayout::fit(Entry &entry, int maxWidth, int dpi)
{
    const char *input = entry.actor->GetInput();
    const std::string text = input ? input : "";
    vtkTextProperty *property = entry.actor->GetTextProperty();
    const bool newText = text != entry.wrapped; // the layer gave a new text
    if (newText)
        entry.original = text;
    if (!newText && entry.wrappedFor == maxWidth && entry.fontSize == property->GetFontSize())
        return false;
    entry.wrapped = wrap(property, entry.original, maxWidth, dpi);
    entry.wrappedFor = maxWidth;
    entry.fontSize = property->GetFontSize();
    if (entry.wrapped != text)
        entry.actor->SetInput(entry.wrapped.c_str());
    const Size size = measure(property, entry.wrapped, dpi);
    entry.width = size.width;
    entry.height = size.height;
    return true;
}

bool CaptionLayout::apply(int width, int height, int dpi, double pixelScale)
{
    const double margin = std::round(kMarginPx * pixelScale);
    const double gap = std::round(kGapPx * pixelScale);
    const int maxWidth = std::max(1, static_cast<int>(width - 2.0 * margin));
    double topLeft = 0.0;     // how far down the top left stack reaches
    double topLeftWide = 0.0; // its widest caption
    double topRight = 0.0;
    double bottomLeft = 0.0;
    bool changed = false;
    const auto place = [&changed](vtkTextActor *actor, double x, double y) {
        const double *at = actor->GetPosition();
        if (at[0] != x || at[1] != y) {
            actor->SetPosition(x, y);
            changed = true;
        }
    };
    for (Entry &entry : m_entries) {
        const char *input = entry.actor->GetInput();
        const bool shown = entry.actor->GetVisibility() && input && *input;
        changed = changed || shown != entry.shown;
        entry.shown = shown;
        if (!shown)
            continue;
        changed = fit(entry, maxWidth, dpi) || changed;
        switch (entry.corner) {
        case Corner::TopLeft:
            place(entry.actor, margin, height - margin - topLeft);
            topLeft += entry.height + gap;
            topLeftWide = std::max(topLeftWide, double(entry.width));
            break;
        case Corner::TopRight:
            // Beside the top left captions when both fit, else below them.
            if (topRight == 0.0 && topLeftWide > 0.0 && topLeftWide + entry.width + 3.0 * margin > width)
                topRight = topLeft;
            place(entry.actor, width - margin, height - margin - topRight);
            topRight += entry.height + gap;
            break;
        case Corner::BottomLeft:
            place(entry.actor, margin, margin + bottomLeft);
            bottomLeft += entry.height + gap;
            break;
        }
    }
    return changed;
}

} // namespace reloki
