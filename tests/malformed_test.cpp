// Malformed input: every case asserts the exact first diagnostic.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>

#include "test_support.h"

namespace sandray::test {
namespace {

TEST(Malformed, UnknownCameraStatementSuggestsKeyword) {
  EXPECT_EQ(firstError("camera \"c\"\n  resolutoin 10 10\nend camera\n"),
            "t.mi:2:3: expected a camera statement or 'end camera' (did you mean 'resolution'?), found 'resolutoin'");
}

TEST(Malformed, LightProfileStatements) {
  EXPECT_EQ(firstError("lightprofile \"lp\" format dxf end lightprofile\n"),
            "t.mi:1:26: expected ies or eulumdat after 'format', found 'dxf'");
  EXPECT_EQ(firstError("lightprofile \"lp\" file 3 end lightprofile\n"),
            "t.mi:1:24: expected a file name after 'file', found integer 3");
  EXPECT_EQ(firstError("lightprofile \"lp\"\n  resolution 8\nend lightprofile\n"),
            "t.mi:3:1: expected the angular resolution after 'resolution', found 'end'");
}

// ----- lexer -----

TEST(Malformed, UnterminatedString) {
  EXPECT_EQ(firstError("echo \"abc\n"), "t.mi:1:6: unterminated string (missing closing '\"')");
}

TEST(Malformed, UnexpectedCharacter) {
  EXPECT_EQ(firstError("echo \"x\" @\n"), "t.mi:1:10: unexpected character '@'");
}

TEST(Malformed, UnexpectedControlCharacter) {
  EXPECT_EQ(firstError("verbose on\n\x01\n"), "t.mi:2:1: unexpected character '\\x01'");
}

TEST(Malformed, MalformedNumberIsReportedOnceAsNumber) {
  SceneRun r;
  r.text("verbose 12abc\n");
  // The lexer reports the word, then the parser sees the number 12.
  EXPECT_EQ(r.errors(), (std::vector<std::string>{
                            "t.mi:1:9: malformed number '12abc'",
                            "t.mi:1:9: expected on, off or a level from 0 to 7 after 'verbose', found integer 12",
                        }));
}

TEST(Malformed, NumberOutOfRange) {
  EXPECT_EQ(firstError("verbose 1e999\n"), "t.mi:1:9: number 1e999 is out of range");
}

TEST(Malformed, OddByteString) {
  EXPECT_EQ(firstError("data \"d\" 3 'abc'\n"), "t.mi:1:12: byte string has an odd number of hex digits");
}

TEST(Malformed, NonHexByteString) {
  EXPECT_EQ(firstError("data \"d\" 2 'zz'\n"), "t.mi:1:13: byte strings hold hexadecimal digits only");
}

TEST(Malformed, UnterminatedByteString) {
  EXPECT_EQ(firstError("data \"d\" 2 '00\n"), "t.mi:1:12: unterminated byte string (missing closing \"'\")");
}

TEST(Malformed, DirectiveNotInColumnOne) {
  SceneRun r;
  r.text(" $include \"x.mi\"\ncamera \"c\" end camera\n");
  // One error: the rest of the directive's line is skipped with it.
  EXPECT_EQ(r.errors(), (std::vector<std::string>{"t.mi:1:2: '$include' must start in column 1"}));
  EXPECT_NE(r.db().find("c"), nullptr);
}

// ----- preprocessor -----

TEST(Malformed, UnknownDirective) {
  EXPECT_EQ(firstError("$frobnicate\n"), "t.mi:1:1: unknown directive '$frobnicate'");
}

TEST(Malformed, IncludeMissingFile) {
  EXPECT_EQ(firstError("$include \"sandray_no_such_file_7f3a.mi\"\n"),
            "t.mi:1:1: include file 'sandray_no_such_file_7f3a.mi' not found in the including file's folder or the "
            "include path (-I)");
}

TEST(Malformed, IncludeMissingAngleFile) {
  EXPECT_EQ(firstError("$include <sandray_no_such_file_7f3a.mi>\n"),
            "t.mi:1:1: include file 'sandray_no_such_file_7f3a.mi' not found in the include path (-I)");
}

TEST(Malformed, IncludeWithoutQuotes) {
  EXPECT_EQ(firstError("$include nope\n"), "t.mi:1:1: $include expects \"file\" or <file>, found 'nope'");
}

TEST(Malformed, ElseWithoutIfdef) {
  EXPECT_EQ(firstError("verbose on\n$else\n"), "t.mi:2:1: $else without $ifdef or $ifndef");
}

TEST(Malformed, EndifWithoutIfdef) {
  EXPECT_EQ(firstError("$endif\n"), "t.mi:1:1: $endif without $ifdef or $ifndef");
}

TEST(Malformed, SecondElse) {
  EXPECT_EQ(firstError("$ifdef \"X\"\n$else\n$else\n$endif\n"), "t.mi:3:1: second $else for the same $ifdef");
}

TEST(Malformed, MissingEndif) {
  EXPECT_EQ(firstError("$ifdef \"X\"\nverbose on\n"), "t.mi:1:1: missing $endif for this $ifdef/$ifndef");
}

TEST(Malformed, IfdefWithoutName) {
  EXPECT_EQ(firstError("$ifdef\n$endif\n"), "t.mi:1:1: $ifdef needs a name");
}

TEST(Malformed, CodeBlockWithoutEnd) {
  SceneRun r;
  r.text("$code\nint x;\n");
  EXPECT_EQ(r.errors(), (std::vector<std::string>{
                            "t.mi:1:1: $code blocks (inline C compiled at parse time) are not supported; build a "
                            "shader library and `link` it",
                            "t.mi:1:1: missing '$end code' for this $code",
                        }));
}

TEST(Malformed, LookupUnknownRegistry) {
  EXPECT_EQ(firstError("$lookup \"nothere\"\n"), "t.mi:1:1: $lookup: no registry named \"nothere\"");
}

// ----- toplevel -----

TEST(Malformed, UnknownStatement) {
  EXPECT_EQ(firstError("frobnicate \"x\"\n"),
            "t.mi:1:1: expected a statement (declare, options, camera, object, instance, render, ...), found 'frobnicate'");
}

TEST(Malformed, StrayEndAtToplevel) {
  EXPECT_EQ(firstError("end camera\n"),
            "t.mi:1:1: expected a statement (declare, options, camera, object, instance, render, ...), found 'end'");
}

TEST(Malformed, VerboseLevelTooHigh) {
  EXPECT_EQ(firstError("verbose 9\n"), "t.mi:1:9: expected on, off or a level from 0 to 7 after 'verbose', found integer 9");
}

TEST(Malformed, VerboseBadWord) {
  EXPECT_EQ(firstError("verbose loud\n"), "t.mi:1:9: expected on, off or a level from 0 to 7 after 'verbose', found 'loud'");
}

TEST(Malformed, LinkWithoutString) {
  EXPECT_EQ(firstError("link mylib\n"), "t.mi:1:6: expected a library file name in quotes after 'link', found 'mylib'");
}

TEST(Malformed, MinVersionBadString) {
  EXPECT_EQ(firstError("min version \"three\"\n"),
            "t.mi:1:13: expected a version of dot-separated numbers such as \"3.14\", found \"three\"");
  SceneRun r;
  r.text("min version \"3.x\"\ncamera \"c\" end camera\n");
  EXPECT_NE(r.db().find("c"), nullptr);  // a malformed version string does not stop reading
}

TEST(Malformed, MinWithoutVersionWord) {
  EXPECT_EQ(firstError("min \"3.4\"\n"), "t.mi:1:5: expected 'version' after 'min', found string \"3.4\"");
}

TEST(Malformed, RenderMissingOptions) {
  EXPECT_EQ(firstError("render \"root\" \"cam\"\n"),
            "t.mi:2:1: expected an options name after the camera instance, found end of input");
}

TEST(Malformed, RenderWithoutArguments) {
  EXPECT_EQ(firstError("render\n"), "t.mi:2:1: expected the root instance group name after 'render', found end of input");
}

TEST(Malformed, MemoryWithoutNumber) {
  EXPECT_EQ(firstError("memory lots\n"), "t.mi:1:8: expected a memory limit in megabytes after 'memory', found 'lots'");
}

TEST(Malformed, EchoWithoutString) {
  EXPECT_EQ(firstError("echo 5\n"), "t.mi:1:6: expected a message in quotes after 'echo', found integer 5");
}

TEST(Malformed, IncrementalNonElement) {
  EXPECT_EQ(firstError("incremental render\n"),
            "t.mi:1:13: expected an element (options, camera, light, material, instance, instgroup, object, shader, "
            "data, lightprofile or a texture) after 'incremental', found 'render'");
}

TEST(Malformed, RegistryItemWithoutValue) {
  EXPECT_EQ(firstError("registry \"r\"\n  value\nend registry\n"),
            "t.mi:3:1: expected the value of the registry item, found 'end'");
}

TEST(Malformed, UnterminatedGuiBlock) {
  EXPECT_EQ(firstError("gui \"g\" {\n"), "t.mi:1:1: unterminated gui block (missing '}')");
}

TEST(Malformed, CodeWithNumber) {
  EXPECT_EQ(firstError("code 12\n"), "t.mi:1:6: expected a file name or byte strings after 'code', found integer 12");
}

// ----- options -----

TEST(Malformed, StringOptionWithTwoNumbers) {
  EXPECT_EQ(firstError("options \"o\"\n  \"my option\" 1 2\nend options\n"),
            "t.mi:2:3: string option \"my option\" takes 1, 3 or 4 numbers, found 2");
}

TEST(Malformed, StringOptionWithoutValue) {
  EXPECT_EQ(firstError("options \"o\"\n  \"x\" (\nend options\n"),
            "t.mi:2:7: expected a boolean, string or number for string option \"x\", found '('");
}

TEST(Malformed, OptionsBadFilterWord) {
  EXPECT_EQ(firstError("options \"o\"\n  filter sinc 1 1\nend options\n"),
            "t.mi:2:10: expected a filter type and its width and height after 'filter', found 'sinc'");
}

TEST(Malformed, OptionsSamplesNotInteger) {
  EXPECT_EQ(firstError("options \"o\"\n  samples on\nend options\n"),
            "t.mi:2:11: expected the minimum and maximum sampling level after 'samples', found 'on'");
}

TEST(Malformed, OptionsContrastGrowthWithoutANumber) {
  EXPECT_EQ(firstError("options \"o\"\n  contrast growth on\nend options\n"),
            "t.mi:2:19: expected a factor the contrast grows by at each level finer than the minimum (sandray's own) "
            "after 'contrast growth', found 'on'");
  // `contrast` alone is still mental ray's colour.
  EXPECT_EQ(firstError("options \"o\"\n  contrast 0.1 0.1\nend options\n"),
            "t.mi:3:1: expected a contrast color (3 or 4 numbers) after 'contrast', found 'end'");
}

TEST(Malformed, OptionsMissingEnd) {
  EXPECT_EQ(firstError("options \"o\"\n  samples 1 2\n"), "t.mi:3:1: expected 'end options', found end of input");
}

// ----- camera -----

TEST(Malformed, CameraResolutionOneNumber) {
  EXPECT_EQ(firstError("camera \"c\"\n  resolution 10\nend camera\n"),
            "t.mi:3:1: expected a width and a height after 'resolution', found 'end'");
}

TEST(Malformed, CameraWrongEnd) {
  EXPECT_EQ(firstError("camera \"c\"\n  focal 1\nend light\n"), "t.mi:3:1: expected 'end camera', found 'end light'");
}

TEST(Malformed, CameraWithoutName) {
  EXPECT_EQ(firstError("camera\n"), "t.mi:2:1: expected a camera name after 'camera', found end of input");
}

// ----- light -----

TEST(Malformed, LightOriginTwoNumbers) {
  EXPECT_EQ(firstError("light \"l\"\n  origin 1 2\nend light\n"),
            "t.mi:3:1: expected a point (3 numbers) after 'origin', found 'end'");
}

TEST(Malformed, LightUnknownStatement) {
  EXPECT_EQ(firstError("light \"l\"\n  \"point\" ()\n  spred 1\nend light\n"),
            "t.mi:3:3: expected a light statement or 'end light' (did you mean 'spread'?), found 'spred'");
}

// ----- material -----

TEST(Malformed, MaterialSecondMainShaderList) {
  EXPECT_EQ(firstError("material \"m\"\n  \"a\" () \"b\" ()\n  opaque\n  \"c\" ()\nend material\n"),
            "t.mi:4:3: material \"m\" has a second main shader list");
}

// ----- instance -----

TEST(Malformed, InstanceTransformWith15Numbers) {
  EXPECT_EQ(firstError("instance \"i\" \"obj\"\n  transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0\nend instance\n"),
            "t.mi:2:3: expected a transform (16 numbers) after 'transform', found 15 numbers");
}

TEST(Malformed, InstanceBadFace) {
  EXPECT_EQ(firstError("instance \"i\" \"obj\"\n  face sideways\nend instance\n"),
            "t.mi:2:8: expected front, back or both after 'face', found 'sideways'");
}

TEST(Malformed, InstanceUnclosedParameters) {
  EXPECT_EQ(firstError("instance \"i\" \"obj\"\n  visible on\n  (a 1\nend instance\n"),
            "t.mi:4:1: expected ',' or ')' after a parameter value, found 'end'");
}

TEST(Malformed, InstanceItemFollowedByParametersIsValid) {
  SceneRun r;
  r.text("instance \"i\" \"obj\"\n  (a 1)\nend instance\n");
  EXPECT_TRUE(r.errors().empty());
  ASSERT_NE(r.db().find("i"), nullptr);
  EXPECT_EQ(r.db().find("i")->element.item, "obj");
  EXPECT_TRUE(r.db().find("i")->element.hasParams);
  EXPECT_EQ(firstError("instance \"i\" \"obj\"\n  bogus 1\nend instance\n"),
            "t.mi:2:3: expected an instance statement or 'end instance', found 'bogus'");
}

// ----- instgroup -----

TEST(Malformed, InstgroupBadMember) {
  EXPECT_EQ(firstError("instgroup \"g\"\n  \"a\" \"b\" (\nend instgroup\n"),
            "t.mi:2:11: expected an instance name or 'end instgroup', found '('");
}

TEST(Malformed, InstgroupMissingEnd) {
  EXPECT_EQ(firstError("instgroup \"g\"\n  \"a\" \"b\"\n"), "t.mi:3:1: expected 'end instgroup', found end of input");
}

TEST(Malformed, InstgroupMergeWithoutDistance) {
  EXPECT_EQ(firstError("instgroup \"g\"\n  merge\nend instgroup\n"),
            "t.mi:3:1: expected a merge distance after 'merge', found 'end'");
}

// ----- textures -----

TEST(Malformed, TextureMissingSource) {
  EXPECT_EQ(firstError("color texture \"t\"\n"),
            "t.mi:2:1: expected a file name, a shader or [width height] pixels for texture \"t\", found end of input");
}

TEST(Malformed, TextureNumberAsSource) {
  EXPECT_EQ(firstError("color texture \"t\" 42\n"),
            "t.mi:1:19: expected a file name, a shader or [width height] pixels for texture \"t\", found integer 42");
}

TEST(Malformed, TextureBadType) {
  EXPECT_EQ(firstError("local integer texture \"t\" \"f.map\"\n"),
            "t.mi:1:7: expected 'color', 'scalar' or 'vector' before 'texture', found 'integer'");
}

TEST(Malformed, TextureMissingTextureWord) {
  EXPECT_EQ(firstError("local filter color \"t\" \"f.map\"\n"),
            "t.mi:1:20: expected 'texture' after the texture type, found string \"t\"");
}

TEST(Malformed, TextureSizeWithOneNumber) {
  EXPECT_EQ(firstError("color texture \"t\" [1] '00'\n"), "t.mi:1:19: expected [width height] or [width height depth]");
}

// ----- user data -----

TEST(Malformed, DataWithoutContent) {
  EXPECT_EQ(firstError("data \"d\"\n"),
            "t.mi:2:1: expected a byte count or a data declaration name for data \"d\", found end of input");
}

TEST(Malformed, DataUnclosedBracket) {
  EXPECT_EQ(firstError("data \"d\" 4 [ '0011'\n"), "t.mi:2:1: expected ']' after the data bytes, found end of input");
}

TEST(Malformed, DataTagWithoutLabel) {
  EXPECT_EQ(firstError("data \"d\" tag \"x\" 4\n"), "t.mi:1:14: expected a label after 'tag', found string \"x\"");
}

// ----- declare -----

TEST(Malformed, DeclareBadParameterType) {
  EXPECT_EQ(firstError("declare shader \"s\" (float x)\nend declare\n"),
            "t.mi:1:21: expected a parameter type (boolean, integer, scalar, vector, color, transform, string, shader, "
            "color texture, light, material, geometry, data, struct, array), found 'float'");
}

TEST(Malformed, DeclareMissingComma) {
  EXPECT_EQ(firstError("declare shader \"s\" (scalar x scalar y)\nend declare\n"),
            "t.mi:1:30: expected ',' or ')' after parameter 'x', found 'scalar'");
}

TEST(Malformed, DeclareParameterWithoutName) {
  EXPECT_EQ(firstError("declare shader \"s\" (integer)\nend declare\n"),
            "t.mi:1:28: expected a parameter name after the type, found ')'");
}

TEST(Malformed, DeclareArrayOfArrays) {
  EXPECT_EQ(firstError("declare shader \"s\" (array array integer x)\nend declare\n"),
            "t.mi:1:27: arrays of arrays are not allowed; wrap the inner array in a struct");
}

TEST(Malformed, DeclareStructWithoutBrace) {
  EXPECT_EQ(firstError("declare shader \"s\" (struct \"st\" integer a)\nend declare\n"),
            "t.mi:1:33: expected '{' to open the struct members, found 'integer'");
}

TEST(Malformed, DeclareStructMissingComma) {
  EXPECT_EQ(firstError("declare shader \"s\" (struct \"st\" { integer a integer b })\nend declare\n"),
            "t.mi:1:45: expected ',' or '}' after a struct member, found 'integer'");
}

TEST(Malformed, DeclareStructWithoutName) {
  EXPECT_EQ(firstError("declare shader \"s\" (struct { integer a })\nend declare\n"),
            "t.mi:1:28: expected a struct parameter name after 'struct', found '{'");
}

TEST(Malformed, DeclareResultStructMissingComma) {
  EXPECT_EQ(firstError("declare shader struct { integer a integer b } \"s\" ()\nend declare\n"),
            "t.mi:1:35: expected ',' or '}' in the result struct, found 'integer'");
}

TEST(Malformed, DeclareDefaultWithoutValue) {
  EXPECT_EQ(firstError("declare shader \"s\" (integer a default)\nend declare\n"),
            "t.mi:1:38: expected a default value for parameter 'a', found ')'");
}

TEST(Malformed, DeclareNameNotQuoted) {
  EXPECT_EQ(firstError("declare shader s (integer a)\nend declare\n"),
            "t.mi:1:16: expected the declared name in quotes, found 's'");
}

TEST(Malformed, DeclareApplyUnknownType) {
  EXPECT_EQ(firstError("declare shader \"s\" (integer a)\n  apply teapot\nend declare\n"),
            "t.mi:2:9: expected a shader type (lens, material, light, shadow, environment, volume, texture, photon, "
            "geometry, displace, emitter, output, lightmap, photonvol, state, contour) after 'apply', found 'teapot'");
}

TEST(Malformed, DeclareUnknownOption) {
  EXPECT_EQ(firstError("declare shader \"s\" (integer a)\n  frob\nend declare\n"),
            "t.mi:2:3: expected a declaration option (version, apply, scanline, trace, shadow, face, gui, ...) or "
            "'end declare', found 'frob'");
}

TEST(Malformed, DeclareMissingEndAtEndOfInput) {
  EXPECT_EQ(firstError("declare shader \"s\" (integer a)\n  version 1\n"),
            "t.mi:3:1: expected 'end declare', found end of input");
}

TEST(Malformed, DeclareMissingEndBeforeNextDeclare) {
  SceneRun r;
  r.text("declare shader \"s\" (integer a)\n  version 1\ndeclare shader \"t\" ()\nend declare\n");
  EXPECT_EQ(r.errors(), (std::vector<std::string>{
                            "t.mi:3:1: expected a declaration option (version, apply, scanline, trace, shadow, face, "
                            "gui, ...) or 'end declare', found 'declare'",
                        }));
  // Recovery stops at the next declaration, which starts on the error token.
  EXPECT_NE(r.db().declaration("t"), nullptr);
}

// ----- phenomenon -----

TEST(Malformed, PhenomenonRootWithoutShader) {
  EXPECT_EQ(firstError("declare phenomenon \"p\" (integer a)\n  root\nend declare\n"),
            "t.mi:3:1: expected the root shader list after 'root', found 'end'");
}

TEST(Malformed, PhenomenonUnknownItem) {
  EXPECT_EQ(firstError("declare phenomenon \"p\" (integer a)\n  frob\nend declare\n"),
            "t.mi:2:3: expected a phenomenon item (shader, material, light, instance, root, output, version, apply, "
            "gui) or 'end declare', found 'frob'");
}

TEST(Malformed, PhenomenonUnclosedShaderParameters) {
  EXPECT_EQ(firstError("declare phenomenon \"p\" (integer a)\n  shader \"s\" \"x\" (a 1\nend declare\n"),
            "t.mi:3:1: expected ',' or ')' after a parameter value, found 'end'");
}

TEST(Malformed, PhenomenonMissingEnd) {
  EXPECT_EQ(firstError("declare phenomenon \"p\" (integer a)\n  root = \"s\"\n"),
            "t.mi:3:1: expected 'end declare', found end of input");
}

// ----- shader lists and values -----

TEST(Malformed, ParameterWithoutValue) {
  EXPECT_EQ(firstError("shader \"s\" \"x\" (a)\n"), "t.mi:1:18: parameter 'a' has no value");
}

TEST(Malformed, SecondParameterWithoutValue) {
  EXPECT_EQ(firstError("shader \"s\" \"x\" (a 1, b)\n"), "t.mi:1:23: parameter 'b' has no value");
}

TEST(Malformed, LeadingCommaInParameters) {
  EXPECT_EQ(firstError("shader \"s\" \"x\" (, a 1)\n"), "t.mi:1:17: expected a parameter name, found ','");
}

TEST(Malformed, UnclosedParameterList) {
  EXPECT_EQ(firstError("shader \"s\" \"x\" (a 1\n"), "t.mi:2:1: expected ',' or ')' after a parameter value, found end of input");
}

TEST(Malformed, StructValueClosedByParen) {
  EXPECT_EQ(firstError("shader \"s\" \"x\" (a {b 1, c 2)\n"), "t.mi:1:28: expected ',' or '}' in a struct value, found ')'");
}

TEST(Malformed, StructValueClosedByBracket) {
  EXPECT_EQ(firstError("shader \"s\" \"x\" (a {b 1 ])\n"), "t.mi:1:24: expected ',' or '}' in a struct value, found ']'");
}

TEST(Malformed, StructMemberWithoutValue) {
  EXPECT_EQ(firstError("shader \"s\" \"x\" (a {b 1, c})\n"), "t.mi:1:26: parameter 'c' has no value");
}

TEST(Malformed, ArrayValueClosedByParen) {
  EXPECT_EQ(firstError("shader \"s\" \"x\" (a [1 2, 3)\n"), "t.mi:1:26: expected ',' or ']' in an array value, found ')'");
}

TEST(Malformed, IncrementalWithoutShader) {
  EXPECT_EQ(firstError("shader \"s\" = incremental \"t\"\n"),
            "t.mi:1:26: expected 'shader' after '= incremental', found string \"t\"");
}

TEST(Malformed, InterfaceWithoutName) {
  EXPECT_EQ(firstError("shader \"s\" \"x\" (a = interface)\n"),
            "t.mi:1:30: expected an interface parameter name after '= interface', found ')'");
}

TEST(Malformed, NamedShaderWithoutCall) {
  EXPECT_EQ(firstError("shader \"s\"\n"),
            "t.mi:2:1: expected a shader (\"name\" (...) or = \"name\") for shader \"s\", found end of input");
}

TEST(Malformed, ShaderCallWithoutParenthesis) {
  EXPECT_EQ(firstError("shader \"s\" \"x\" a 1)\n"), "t.mi:1:16: expected '(' after shader \"x\", found 'a'");
}

TEST(Malformed, CallMissingOptions) {
  EXPECT_EQ(firstError("call \"s\" (a 1), \"cam\"\n"),
            "t.mi:2:1: expected an options name after the camera instance, found end of input");
}

// ----- objects -----

TEST(Malformed, ObjectWithoutName) {
  EXPECT_EQ(firstError("object\n  group\n  end group\nend object\n"),
            "t.mi:2:3: expected an object name after 'object', found 'group'");
}

TEST(Malformed, ObjectUnknownStatement) {
  EXPECT_EQ(firstError("object \"o\"\n  visble on\nend object\n"),
            "t.mi:2:3: expected an object statement or 'end object' (did you mean 'visible'?), found 'visble'");
}

TEST(Malformed, ObjectTransformWithFourNumbers) {
  EXPECT_EQ(firstError("object \"o\"\n  visible on\n  transform 1 0 0 1\nend object\n"),
            "t.mi:3:3: expected a transform (16 numbers) after 'transform', found 4 numbers");
}

TEST(Malformed, VectorWithTwoNumbers) {
  EXPECT_EQ(firstError("object \"o\"\n  group\n    0 0 0\n    1 0\n    v 0\n  end group\nend object\n"),
            "t.mi:5:5: expected a vector (3 numbers) in group, found 'v' after 2 numbers");
}

TEST(Malformed, VectorIndexOutOfRange) {
  EXPECT_EQ(firstError("object \"o\"\n  group\n    0 0 0\n    v 5\n  end group\nend object\n"),
            "t.mi:4:7: vector index 5 is out of range (the group has 1 vector)");
}

TEST(Malformed, VertexIndexOutOfRange) {
  EXPECT_EQ(firstError("object \"o\"\n  group\n    0 0 0 1 0 0 0 1 0\n    v 0 v 1 v 2\n    c 0 1 3\n  end group\nend object\n"),
            "t.mi:5:11: vertex index 3 is out of range (the group has 3 vertices)");
}

TEST(Malformed, PolygonWithTwoVertices) {
  EXPECT_EQ(firstError("object \"o\"\n  group\n    0 0 0 1 0 0 0 1 0\n    v 0 v 1 v 2\n    c 0 1\n  end group\nend object\n"),
            "t.mi:5:5: a polygon needs at least 3 vertex indices, found 2");
}

TEST(Malformed, HoleInStrip) {
  EXPECT_EQ(firstError("object \"o\"\n  group\n    0 0 0 1 0 0 0 1 0 1 1 0\n    v 0 v 1 v 2 v 3\n"
                       "    strip 0 1 2 hole 1 2 3\n  end group\nend object\n"),
            "t.mi:5:17: 'hole' is allowed only in polygons (c, p)");
}

TEST(Malformed, HoleTooEarly) {
  EXPECT_EQ(firstError("object \"o\"\n  group\n    0 0 0 1 0 0 0 1 0\n    v 0 v 1 v 2\n"
                       "    p 0 1 hole 0 1 2\n  end group\nend object\n"),
            "t.mi:5:11: a polygon or hole needs at least 3 vertices before 'hole'");
}

TEST(Malformed, NanOrInfinityInAGroupVector) {
  EXPECT_EQ(firstError("object \"o\"\n  group\n    0 0 0\n    1 nan 0\n"),
            "t.mi:4:7: 'nan' is not a finite number: every vector component of a group must be one");
  EXPECT_EQ(firstError("object \"o\"\n  group\n    0 0 0\n    Inf 1 0\n"),
            "t.mi:4:5: 'Inf' is not a finite number: every vector component of a group must be one");
}

TEST(Malformed, VertexAfterPolygons) {
  EXPECT_EQ(firstError("object \"o\"\n  group\n    0 0 0 1 0 0 0 1 0\n    v 0 v 1\n    c 0 1 1\n    v 2\n"
                       "  end group\nend object\n"),
            "t.mi:6:5: vertex after the first polygon: all 'v' lines of a group come before its polygons");
}

TEST(Malformed, TaggedPolygonWithoutLabel) {
  EXPECT_EQ(firstError("object \"o\"\n  tagged\n  group\n    0 0 0\n    v 0\n    c \"mtl\" 0 0 0\n  end group\nend object\n"),
            "t.mi:6:7: expected an integer label after the polygon keyword in a tagged object, found string \"mtl\"");
}

TEST(Malformed, TaggedPolygonLabelTakesFirstInteger) {
  EXPECT_EQ(firstError("object \"o\"\n  tagged\n  group\n    0 0 0 1 0 0 0 1 0\n    v 0 v 1 v 2\n    c 0 1 2\n"
                       "  end group\nend object\n"),
            "t.mi:6:5: a polygon needs at least 3 vertex indices, found 2 (the object is tagged: the first integer is "
            "the polygon's label)");
}

TEST(Malformed, GroupMissingEnd) {
  EXPECT_EQ(firstError("object \"o\"\n  group\n    0 0 0\n    v 0\n"), "t.mi:2:3: missing 'end group'");
}

TEST(Malformed, TrilistTriangleCountMismatch) {
  EXPECT_EQ(firstError("object \"o\"\n  trilist vertex 3 p triangle 1\n    0 0 0 1 0 0 0 1 0\n    0 0 1\n"
                       "  end trilist\nend object\n"),
            "t.mi:5:3: trilist expects 4 triangle integers (label and 3 indices per triangle), found 'end' after 3");
}

TEST(Malformed, TrilistVertexCountMismatch) {
  EXPECT_EQ(firstError("object \"o\"\n  trilist vertex 2 p triangle 1\n    0 0 0 1 0\n  end trilist\nend object\n"),
            "t.mi:4:3: trilist expects 6 vertex numbers (2 vertices x 3), found 'end' after 5");
}

TEST(Malformed, TrilistIndexOutOfRange) {
  EXPECT_EQ(firstError("object \"o\"\n  trilist vertex 3 p triangle 1\n    0 0 0 1 0 0 0 1 0\n    0 0 1 3\n"
                       "  end trilist\nend object\n"),
            "t.mi:4:11: trilist vertex index 3 is out of range (3 vertices)");
}

TEST(Malformed, Trilist33Form) {
  EXPECT_EQ(firstError("object \"o\"\n  trilist vector 3 p triangle 1\n  end trilist\nend object\n"),
            "t.mi:2:3: the mental ray 3.3 trilist form ('trilist vector ...') is not supported; write the 3.4 form "
            "'trilist vertex N p ... triangle M'");
}

TEST(Malformed, TrilistWithoutPositions) {
  EXPECT_EQ(firstError("object \"o\"\n  trilist vertex 3 triangle 1\n  end trilist\nend object\n"),
            "t.mi:2:20: expected 'p' after the trilist vertex count (positions come first), found 'triangle'");
}

TEST(Malformed, TrilistTextureWithoutDimension) {
  EXPECT_EQ(firstError("object \"o\"\n  trilist vertex 3 p t triangle 1\n  end trilist\nend object\n"),
            "t.mi:2:24: expected the dimension of each 't' space, found 'triangle'");
}

TEST(Malformed, TrilistTextureDimensionTooLarge) {
  EXPECT_EQ(firstError("object \"o\"\n  trilist vertex 3 p t 7 triangle 1\n  end trilist\nend object\n"),
            "t.mi:2:24: trilist 't' dimension must be 1 to 4, found 7");
}

TEST(Malformed, TrilistWrongEnd) {
  EXPECT_EQ(firstError("object \"o\"\n  trilist vertex 1 p triangle 0\n    0 0 0\n  end object\n"),
            "t.mi:4:3: expected 'end trilist', found 'end object'");
}

// ----- namespaces -----

TEST(Malformed, MissingEndNamespace) {
  EXPECT_EQ(firstError("namespace \"n\"\n  camera \"c\"\n  end camera\n"),
            "t.mi:1:1: missing 'end namespace' for namespace \"n\"");
}

TEST(Malformed, QualifiedNamespaceName) {
  SceneRun r;
  r.text("namespace \"a::b\"\nend namespace\n");
  EXPECT_EQ(r.errors(), (std::vector<std::string>{
                            "t.mi:1:1: a namespace name must be a plain name, found \"a::b\"",
                        }));
}

TEST(Malformed, ExtraEndNamespace) {
  SceneRun r;
  r.text("namespace \"n\"\n  camera \"c\"\n  end camera\nend namespace\nend namespace\n");
  EXPECT_EQ(r.errors(), (std::vector<std::string>{"t.mi:5:1: 'end namespace' without a matching 'namespace'"}));
}

// ----- recovery -----

TEST(Malformed, RecoveryAfterBrokenCamera) {
  SceneRun r;
  r.text("camera \"bad\"\n  resolution x\nend camera\ncamera \"good\"\n  resolution 10 10\nend camera\n");
  EXPECT_EQ(r.errors(),
            (std::vector<std::string>{"t.mi:2:14: expected a width and a height after 'resolution', found 'x'"}));
  EXPECT_EQ(r.db().find("bad"), nullptr);
  ASSERT_NE(r.db().find("good"), nullptr);
}

TEST(Malformed, RecoveryAfterBrokenObject) {
  SceneRun r;
  r.text("object \"o\"\n  group\n    0 0 0\n    v 7\n    c 0 0 0\n  end group\nend object\n"
         "instance \"i\" \"o\"\nend instance\n");
  EXPECT_EQ(r.errors(),
            (std::vector<std::string>{"t.mi:4:7: vector index 7 is out of range (the group has 1 vector)"}));
  EXPECT_EQ(r.db().find("o"), nullptr);
  ASSERT_NE(r.db().find("i"), nullptr);
}

TEST(Malformed, RecoveryAfterBrokenShaderCall) {
  SceneRun r;
  r.text("shader \"s\" \"x\" (a [1 2)\nlight \"l\"\n  origin 0 0 0\nend light\n");
  EXPECT_EQ(r.errors(), (std::vector<std::string>{"t.mi:1:23: expected ',' or ']' in an array value, found ')'"}));
  EXPECT_EQ(r.db().find("s"), nullptr);
  ASSERT_NE(r.db().find("l"), nullptr);
}

TEST(Malformed, RecoveryAfterLexerError) {
  SceneRun r;
  r.text("echo \"x\" @\ninstgroup \"g\"\nend instgroup\n");
  EXPECT_EQ(r.errors(), (std::vector<std::string>{"t.mi:1:10: unexpected character '@'"}));
  ASSERT_NE(r.db().find("g"), nullptr);
}

TEST(Malformed, RecoveryInsideNamespace) {
  SceneRun r;
  r.text("namespace \"n\"\n  frob\n  camera \"c\"\n  end camera\nend namespace\n");
  EXPECT_EQ(r.errors(), (std::vector<std::string>{
                            "t.mi:2:3: expected a statement (declare, options, camera, object, instance, render, ...), "
                            "found 'frob'",
                        }));
  ASSERT_NE(r.db().find("n::c"), nullptr);
}

// ----- inputs that must not crash -----

TEST(Malformed, DeeplyNestedArrayStops) {
  std::string mi = "shader \"s\" \"x\" (a " + std::string(100, '[') + "1" + std::string(100, ']') + ")\n";
  // The first value is depth 0, so the 66th '[' (column 19 + 65) is too deep.
  EXPECT_EQ(firstError(mi), "t.mi:1:84: values nested deeper than 64 levels");
}

TEST(Malformed, TenThousandParenthesesTerminate) {
  SceneRun r;
  r.text(std::string(10000, '(') + "\n");
  ASSERT_FALSE(r.errors().empty());
  EXPECT_EQ(r.errors().front(),
            "t.mi:1:1: expected a statement (declare, options, camera, object, instance, render, ...), found '('");
}

TEST(Malformed, TenThousandParenthesesInValueTerminate) {
  SceneRun r;
  r.text("shader \"s\" \"x\" (a " + std::string(10000, '(') + "\n");
  ASSERT_FALSE(r.errors().empty());
  EXPECT_EQ(r.errors().front(), "t.mi:1:19: expected a value, found '('");
}

TEST(Malformed, RandomBytesTerminate) {
  std::mt19937 gen(20240611u);
  std::string mi;
  mi.reserve(64 * 1024);
  for (int i = 0; i < 64 * 1024; ++i) mi.push_back(static_cast<char>(gen() & 0xff));
  SceneRun r;
  r.text(mi);
  EXPECT_FALSE(r.errors().empty());
  for (const std::string& e : r.errors()) EXPECT_EQ(e.rfind("t.mi:", 0), 0u) << e;
}

}  // namespace
}  // namespace sandray::test
