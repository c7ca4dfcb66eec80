#pragma once
/// \file markup.hpp
/// Text for XML and HTML: what every file loopdyn writes in markup (the MuJoCo model, the 3D page
/// and its sketch, the report pages) puts between its tags and into its attributes.

#include <string>
#include <string_view>

namespace loopdyn {

/// `text` as XML (and HTML) character data or a quoted attribute value: & < > " ' as references
/// (&amp; &lt; &gt; &quot; &#39;), and control characters other than newline and tab, which XML 1.0
/// does not allow, as spaces.
std::string xml_escaped(std::string_view text);

}  // namespace loopdyn
