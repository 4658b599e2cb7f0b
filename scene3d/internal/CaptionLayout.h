#pragma once

// Internal to scene3d (includes VTK): never include from outside scene3d/.

#include <string>
#include <vector>

class vtkTextActor;

namespace reloki {

/// Keeps the 3D view's captions apart and inside the view however narrow it
/// is: each is wrapped at its spaces to the view's width, the top right one
/// moves below the top left one when the two do not fit side by side, and
/// captions of one corner stack away from it in the order they were added.
class CaptionLayout {
public:
    enum class Corner { TopLeft, TopRight, BottomLeft };

    /// `caption` stays the layer's: it may change its text at any time, and
    /// the next apply() wraps the new text.
    void add(vtkTextActor *caption, Corner corner);
    /// Positions every visible caption for a view of `width` x `height`
    /// device pixels whose text renders at `dpi`; `pixelScale` is the
    /// device pixel ratio (margins are 96 dpi pixels). Whether any caption
    /// moved, was wrapped anew, showed or hid since the last call.
    bool apply(int width, int height, int dpi, double pixelScale);

private:
    struct Entry {
        vtkTextActor *actor = nullptr;
        Corner corner = Corner::TopLeft;
        std::string original; ///< the layer's text
        std::string wrapped;  ///< as shown
        int wrappedFor = -1;  ///< the width it was wrapped for
        int fontSize = 0;     ///< and the font size
        int width = 0;        ///< its size as shown, device pixels
        int height = 0;
        bool shown = false; ///< at the last apply
    };
    /// Whether the caption was wrapped anew.
    bool fit(Entry &entry, int maxWidth, int dpi);

    std::vector<Entry> m_entries;
};

} // namespace reloki
