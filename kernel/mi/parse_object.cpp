// Objects: flags, polygon groups (vectors, vertices, polygons) and triangle lists.
// This is the hot path for large scenes: values go straight into flat arrays.
#include <algorithm>
#include <cctype>
#include <limits>

#include "mi/parser.h"

namespace sandray::mi {

Element Parser::parseObject() {
  Element e;
  e.kind = ElementKind::Object;
  e.location = peek().location;
  consume();
  if (peek().is(TokenKind::String) || (peek().is(TokenKind::Symbol) && !isPhraseStart(BlockKind::Object, peek()) &&
                                       !atSymbol("group") && !atSymbol("trilist"))) {
    e.name = qualify(peek().text);
    consume();
  } else {
    fail(peek().location, "expected an object name after 'object', found " + peek().describe());
  }
  e.geometry = std::make_unique<ObjectGeometry>();
  ObjectGeometry& geo = *e.geometry;
  bool tagged = false;
  while (!atSymbol("end")) {
    if (peek().is(TokenKind::End)) failExpected("'end object'");
    if (atSymbol("group")) {
      geo.groups.emplace_back();
      parseGroup(geo.groups.back(), tagged);
      continue;
    }
    if (atSymbol("trilist")) {
      geo.trilists.emplace_back();
      parseTrilist(geo.trilists.back());
      continue;
    }
    if (atSymbol("hair")) {
      geo.other.push_back(parseRaw("hair", {"hair"}));
      continue;
    }
    if (atSymbol("subdivision") && atSymbol("surface", 1)) {
      geo.other.push_back(parseRaw("subdivision surface", {"subdivision", "surface"}));
      continue;
    }
    if (atSymbol("ccmesh")) {
      geo.other.push_back(parseRaw("ccmesh", {"ccmesh"}));
      continue;
    }
    Statement s;
    if (matchStatement(BlockKind::Object, s)) {
      if (s.keyword == "tagged") tagged = s.args.empty() || s.args[0].boolean;
      if (s.keyword == "transform" && s.args.size() != 16)
        fail(s.location, "expected a transform (16 numbers) after 'transform', found " + std::to_string(s.args.size()) + " numbers");
      if (s.keyword == "basis")
        geo.bases.push_back(std::move(s));
      else
        e.statements.push_back(std::move(s));
      continue;
    }
    Element dummy;
    parseBlockStatements(BlockKind::Object, dummy, "object");
    return e;
  }
  expectEnd("object");
  return e;
}

void Parser::parseGroup(ObjectGroup& g, bool tagged) {
  SourceLocation groupAt = peek().location;
  consume();  // group
  if (peek().is(TokenKind::String)) {
    g.name = peek().text;
    consume();
  }
  if (acceptSymbol("merge")) {
    g.hasMerge = true;
    g.merge = expectNumber("a merge distance after 'merge'");
  }
  // Vectors: triples of numbers. C's printf writes NaN and infinity as words, which an
  // exporter may pass on: named as what they are rather than as a misplaced polygon.
  auto rejectNonFinite = [&](const Token& c) {
    std::string w = c.is(TokenKind::Symbol) ? c.text : "";
    std::transform(w.begin(), w.end(), w.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (w == "nan" || w == "inf" || w == "infinity")
      fail(c.location, "'" + c.text + "' is not a finite number: every vector component of a group must be one");
  };
  for (;;) {
    const Token& t = peek();
    rejectNonFinite(t);
    if (!t.isNumber()) break;
    float xyz[3];
    for (int i = 0; i < 3; ++i) {
      const Token& c = peek();
      rejectNonFinite(c);
      if (!c.isNumber())
        fail(c.location, "expected a vector (3 numbers) in group, found " + c.describe() + " after " + std::to_string(i) +
                             (i == 1 ? " number" : " numbers"));
      double v = c.number;
      if (v > std::numeric_limits<float>::max() || v < -std::numeric_limits<float>::max())
        fail(c.location, "vector component " + std::string(c.spelling()) + " is outside the range of a 32-bit float");
      xyz[i] = static_cast<float>(v);
      consume();
    }
    g.vectors.push_back(xyz[0]);
    g.vectors.push_back(xyz[1]);
    g.vectors.push_back(xyz[2]);
  }
  while (atSymbol("v")) parseVertex(g);
  // Geometry: polygons, strips, fans, and free-form statements.
  for (;;) {
    const Token& t = peek();
    if (t.is(TokenKind::End)) fail(groupAt, "missing 'end group'");
    if (!t.is(TokenKind::Symbol)) {
      failExpected("a polygon (c, cp, p), strip, fan, curve, surface or 'end group'");
    }
    const std::string& w = t.text;
    if (w == "end") break;
    if (w == "c" || w == "cp") {
      parsePolygon(g, PolygonRun::Kind::Convex, tagged);
    } else if (w == "p") {
      parsePolygon(g, PolygonRun::Kind::General, tagged);
    } else if (w == "strip") {
      parsePolygon(g, PolygonRun::Kind::Strip, tagged);
    } else if (w == "fan") {
      parsePolygon(g, PolygonRun::Kind::Fan, tagged);
    } else if (w == "v") {
      fail(t.location, "vertex after the first polygon: all 'v' lines of a group come before its polygons");
    } else if (w == "subdivision" && atSymbol("surface", 1)) {
      g.other.push_back(parseRaw("subdivision surface", {"subdivision", "surface"}));
    } else {
      Statement s;
      if (!matchStatement(BlockKind::Group, s))
        failExpected("a polygon (c, cp, p), strip, fan, curve, surface or 'end group'");
      g.other.push_back(std::move(s));
    }
  }
  expectEnd("group");
  g.vectors.shrink_to_fit();
  g.vertexData.shrink_to_fit();
  g.indices.shrink_to_fit();
  g.polygonSizes.shrink_to_fit();
}

void Parser::parseVertex(ObjectGroup& g) {
  SourceLocation at = peek().location;
  consume();  // v
  uint32_t vectorCount = static_cast<uint32_t>(g.vectors.size() / 3);
  auto index = [&](const char* what) -> uint32_t {
    const Token& t = peek();
    if (!t.is(TokenKind::Integer)) failExpected(std::string("a vector index") , what);
    if (t.integer < 0 || static_cast<uint64_t>(t.integer) >= vectorCount)
      fail(t.location, "vector index " + std::string(t.spelling()) + " is out of range (the group has " + std::to_string(vectorCount) +
                           (vectorCount == 1 ? " vector)" : " vectors)"));
    uint32_t v = static_cast<uint32_t>(t.integer);
    consume();
    return v;
  };
  VertexLayout layout;
  uint32_t ints[64];
  size_t n = 0;
  ints[n++] = index("after 'v'");
  if (acceptSymbol("n")) {
    layout.normal = 1;
    ints[n++] = index("after 'n'");
  }
  if (acceptSymbol("d")) {
    while (peek().is(TokenKind::Integer) && layout.derivs < 5) {
      ints[n++] = index("after 'd'");
      ++layout.derivs;
    }
    if (layout.derivs != 2 && layout.derivs != 3 && layout.derivs != 5)
      fail(at, "'d' takes 2, 3 or 5 vector indices, found " + std::to_string(layout.derivs));
  }
  while (atSymbol("t")) {
    consume();
    uint8_t count = 0;
    while (peek().is(TokenKind::Integer) && count < 3 && n < 60) {
      ints[n++] = index("after 't'");
      ++count;
    }
    if (count != 1 && count != 3) fail(at, "'t' takes 1 or 3 vector indices, found " + std::to_string(count));
    if (layout.textures.size() >= 16) fail(at, "more than 16 texture spaces on one vertex");
    layout.textures.push_back(count);
  }
  if (acceptSymbol("m")) {
    layout.motion = 1;
    ints[n++] = index("after 'm'");
  }
  while (atSymbol("u")) {
    consume();
    if (layout.users >= 16 || n >= 62) fail(at, "more than 16 user vectors on one vertex");
    ints[n++] = index("after 'u'");
    ++layout.users;
  }
  if (atSymbol("cusp") || atSymbol("conic") || atSymbol("corner") || atSymbol("dart")) {
    const std::string& f = peek().text;
    layout.flag = f == "cusp" ? 1 : f == "conic" ? 2 : f == "corner" ? 3 : 4;
    consume();
    if (layout.flag <= 2 && peek().isNumber()) {
      layout.flagHasValue = true;
      float value = static_cast<float>(peek().number);
      uint32_t bits;
      static_assert(sizeof bits == sizeof value);
      __builtin_memcpy(&bits, &value, sizeof bits);
      ints[n++] = bits;
      consume();
    }
  }
  appendVertex(g, layout, ints, n);
}

void Parser::parsePolygon(ObjectGroup& g, PolygonRun::Kind kind, bool tagged) {
  SourceLocation at = peek().location;
  consume();  // c, cp, p, strip, fan
  int32_t material = -1;
  bool labelled = false;
  if (tagged) {
    const Token& t = peek();
    if (!t.is(TokenKind::Integer)) failExpected("an integer label", "after the polygon keyword in a tagged object");
    material = static_cast<int32_t>(t.integer);
    labelled = true;
    consume();
  } else if (peek().is(TokenKind::String)) {
    std::string name = qualify(peek().text);
    consume();
    int32_t found = -1;
    for (size_t i = 0; i < g.materialNames.size(); ++i)
      if (g.materialNames[i] == name) found = static_cast<int32_t>(i);
    if (found < 0) {
      found = static_cast<int32_t>(g.materialNames.size());
      g.materialNames.push_back(std::move(name));
    }
    material = found;
  }
  uint32_t firstIndex = static_cast<uint32_t>(g.indices.size());
  uint32_t loopStart = firstIndex;
  bool hasHole = false;
  for (;;) {
    const Token& t = peek();
    if (t.is(TokenKind::Integer)) {
      if (t.integer < 0 || static_cast<uint64_t>(t.integer) >= g.vertexCount)
        fail(t.location, "vertex index " + std::string(t.spelling()) + " is out of range (the group has " + std::to_string(g.vertexCount) +
                           (g.vertexCount == 1 ? " vertex)" : " vertices)"));
      g.indices.push_back(static_cast<uint32_t>(t.integer));
      consume();
    } else if (t.isSymbol("hole")) {
      if (kind != PolygonRun::Kind::General && kind != PolygonRun::Kind::Convex)
        fail(t.location, "'hole' is allowed only in polygons (c, p)");
      if (g.indices.size() - loopStart < 3)
        fail(t.location, "a polygon or hole needs at least 3 vertices before 'hole'");
      consume();
      hasHole = true;
      loopStart = static_cast<uint32_t>(g.indices.size());
      g.holes.push_back(PolygonHole{g.polygonCount, loopStart});
    } else {
      break;
    }
  }
  uint32_t lastLoop = static_cast<uint32_t>(g.indices.size()) - loopStart;
  if (lastLoop < 3)
    fail(at, std::string(hasHole ? "a hole" : "a polygon") + " needs at least 3 vertex indices, found " + std::to_string(lastLoop) +
                 (tagged && !hasHole ? " (the object is tagged: the first integer is the polygon's label)" : ""));
  appendPolygon(g, kind, material, labelled, firstIndex, hasHole);
}

void Parser::parseTrilist(TriangleList& t) {
  SourceLocation at = peek().location;
  consume();  // trilist
  if (atSymbol("vector")) fail(at, "the mental ray 3.3 trilist form ('trilist vector ...') is not supported; write the 3.4 form 'trilist vertex N p ... triangle M'");
  expectSymbol("vertex", "after 'trilist'");
  int64_t nv = expectInteger("a vertex count after 'trilist vertex'");
  if (nv < 0 || nv > (int64_t(1) << 31)) fail(at, "trilist vertex count out of range");
  t.vertexCount = static_cast<uint32_t>(nv);
  expectSymbol("p", "after the trilist vertex count (positions come first)");
  t.layout.push_back("p");
  uint32_t floats = 3;
  for (;;) {
    if (acceptSymbol("n")) {
      t.layout.push_back("n");
      floats += 3;
    } else if (acceptSymbol("d")) {
      t.layout.push_back("d");
      floats += 6;
    } else if (acceptSymbol("d2")) {
      t.layout.push_back("d2");
      floats += 9;
    } else if (atSymbol("m") || atSymbol("b")) {
      std::string w = peek().text;
      consume();
      int64_t k = peek().is(TokenKind::Integer) ? expectInteger("a count") : 1;
      if (k < 0 || k > 64) fail(at, "trilist '" + w + "' count out of range");
      t.layout.push_back(w + " " + std::to_string(k));
      floats += static_cast<uint32_t>(3 * k);
    } else if (atSymbol("t") || atSymbol("u")) {
      std::string w = peek().text;
      consume();
      std::string entry = w;
      int dims = 0;
      while (peek().is(TokenKind::Integer)) {
        int64_t d = peek().integer;
        if (d < 1 || d > 4) fail(peek().location, "trilist '" + w + "' dimension must be 1 to 4, found " + std::string(peek().spelling()));
        entry += " " + std::string(peek().spelling());
        floats += static_cast<uint32_t>(d);
        consume();
        ++dims;
        if (dims > 64) fail(at, "too many trilist texture spaces");
      }
      if (dims == 0) fail(peek().location, "expected the dimension of each '" + w + "' space, found " + peek().describe());
      t.layout.push_back(entry);
    } else {
      break;
    }
  }
  t.floatsPerVertex = floats;
  expectSymbol("triangle", "after the trilist vertex layout");
  int64_t nt = expectInteger("a triangle count after 'triangle'");
  if (nt < 0 || nt > (int64_t(1) << 31)) fail(at, "trilist triangle count out of range");
  t.triangleCount = static_cast<uint32_t>(nt);

  uint64_t floatCount = uint64_t(t.vertexCount) * floats;
  bool bracket = peek().is(TokenKind::LBracket);
  if (bracket) consume();
  t.vertices.reserve(floatCount);
  for (uint64_t i = 0; i < floatCount; ++i) {
    const Token& tok = peek();
    if (!tok.isNumber())
      fail(tok.location, "trilist expects " + std::to_string(floatCount) + " vertex numbers (" + std::to_string(t.vertexCount) +
                             " vertices x " + std::to_string(floats) + "), found " + tok.describe() + " after " + std::to_string(i));
    t.vertices.push_back(static_cast<float>(tok.number));
    consume();
  }
  if (bracket) expect(TokenKind::RBracket, "after the trilist vertices");
  bracket = peek().is(TokenKind::LBracket);
  if (bracket) consume();
  uint64_t intCount = uint64_t(t.triangleCount) * 4;
  t.indices.reserve(uint64_t(t.triangleCount) * 3);
  for (uint64_t i = 0; i < intCount; ++i) {
    const Token& tok = peek();
    if (!tok.is(TokenKind::Integer))
      fail(tok.location, "trilist expects " + std::to_string(intCount) + " triangle integers (label and 3 indices per triangle), found " +
                             tok.describe() + " after " + std::to_string(i));
    if (i % 4 == 0) {
      uint32_t label = static_cast<uint32_t>(tok.integer);
      if (t.labels.empty() || t.labels.back().label != label)
        t.labels.push_back(TriangleList::LabelRun{static_cast<uint32_t>(i / 4), label});
    } else {
      if (tok.integer < 0 || static_cast<uint64_t>(tok.integer) >= t.vertexCount)
        fail(tok.location, "trilist vertex index " + std::string(tok.spelling()) + " is out of range (" +
                               std::to_string(t.vertexCount) + " vertices)");
      t.indices.push_back(static_cast<uint32_t>(tok.integer));
    }
    consume();
  }
  if (bracket) expect(TokenKind::RBracket, "after the trilist triangles");
  while (!atSymbol("end")) {
    if (peek().is(TokenKind::End)) fail(at, "missing 'end trilist'");
    Statement s;
    if (!matchStatement(BlockKind::Group, s)) failExpected("'end trilist'");
    t.approximations.push_back(std::move(s));
  }
  expectEnd("trilist");
}

}  // namespace sandray::mi
