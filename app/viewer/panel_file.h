// Panel sections of the hand-off work (drawn by draw_panel, app/viewer/panel.cpp): the File
// section (open, recent, reload, save scene, copy command, bookmarks, turntable) and the
// resolution entry. Between ImGui::NewFrame and Render.
#pragma once

#include "app/viewer_core/view_settings.h"

namespace oc {

// The File section; what was asked goes into `a`.
void file_section(const FileInfo& info, FileActions& a);
// The saved views and the turntable, drawn in the Camera section (their state and actions are
// the File section's structs: the hand-off keeps them).
void camera_views(const FileInfo& info, FileActions& a);

// The resolution as a decimal number: a text entry parsed with parse_decimal (the same double
// as --res from the same text), shown with the digits it needs (decimal_text), and a logarithmic
// slider that snaps to 3 significant digits (a decimal that a command line can repeat). Sets
// a.rebuild when a new value is entered (Enter, leaving the entry, or releasing the slider).
void resolution_field(ViewSettings& s, const PanelInfo& info, PanelActions& a);

}  // namespace oc
