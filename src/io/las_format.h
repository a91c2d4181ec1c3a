// src/io/las_format.h — internal: the layout of a LAS file that the LAS reader and writer share
// (not installed).
//
// In: nothing; out: byte offsets, sizes and codes of the ASPRS LAS specification, version 1.4
// revision 15 (R15, 2019), which also describes 1.0 to 1.3: the Public Header Block (§2.4), the
// Variable Length Record header (§2.5), the Point Data Record Formats 0-10 (§2.6) and the Extra
// Bytes VLR (§4.3). All LAS numbers are little-endian (§2).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace vcm::detail::las {

// ---- Public Header Block (§2.4, table "Public Header Block"): byte offsets ---------------------
inline constexpr std::string_view signature = "LASF";  //!< char[4] "File Signature" at 0
inline constexpr std::size_t global_encoding_at = 6;   //!< uint16 bit field
inline constexpr std::size_t version_major_at = 24;    //!< uint8
inline constexpr std::size_t version_minor_at = 25;    //!< uint8
inline constexpr std::size_t system_identifier_at = 26;    //!< char[32]
inline constexpr std::size_t generating_software_at = 58;  //!< char[32]
inline constexpr std::size_t creation_day_at = 90;     //!< uint16, day of the year, 1 = January 1
inline constexpr std::size_t creation_year_at = 92;    //!< uint16, four digits
inline constexpr std::size_t header_size_at = 94;      //!< uint16
inline constexpr std::size_t point_data_offset_at = 96;  //!< uint32 "Offset to Point Data"
inline constexpr std::size_t vlr_count_at = 100;       //!< uint32 "Number of VLRs"
inline constexpr std::size_t point_format_at = 104;    //!< uint8 "Point Data Record Format"
inline constexpr std::size_t record_length_at = 105;   //!< uint16 "Point Data Record Length"
inline constexpr std::size_t legacy_point_count_at = 107;   //!< uint32
inline constexpr std::size_t legacy_by_return_at = 111;     //!< uint32[5]
inline constexpr std::size_t scale_at = 131;   //!< double[3]: X, Y, Z scale factors
inline constexpr std::size_t offset_at = 155;  //!< double[3]: X, Y, Z offsets
/// double[6]: max X, min X, max Y, min Y, max Z, min Z
inline constexpr std::size_t bounds_at = 179;
// LAS 1.3 adds (up to 235):
/// uint64 "Start of Waveform Data Packet Record"
inline constexpr std::size_t waveform_start_at = 227;
// LAS 1.4 adds (up to 375):
inline constexpr std::size_t evlr_start_at = 235;    //!< uint64 "Start of first EVLR"
inline constexpr std::size_t evlr_count_at = 243;    //!< uint32
inline constexpr std::size_t point_count_at = 247;   //!< uint64 "Number of Point Records"
inline constexpr std::size_t by_return_at = 255;     //!< uint64[15] "Number of Points by Return"

/// The Public Header Block's size for versions 1.0 to 1.4 (the "Header Size" may be larger: bytes
/// that an application appended, which the LAS 1.0-1.3 texts allow).
[[nodiscard]] constexpr std::size_t header_size(unsigned version_minor) {
  return version_minor >= 4 ? 375 : version_minor == 3 ? 235 : 227;
}
inline constexpr unsigned newest_minor_version = 4;

/// Global Encoding bit 4, "WKT": the coordinate reference system, if any, is WKT (§2.4, table
/// "Global Encoding - Bit Field Encoding"); point formats 6-10 use WKT, not GeoTIFF (§2.2).
inline constexpr std::uint16_t global_encoding_wkt = 1U << 4;

// ---- Point Data Records (§2.6) ----------------------------------------------------------------
/// Bytes of the fields that Point Data Record Formats 0 to 10 define (§2.6.1-2.6.11); a "Point
/// Data Record Length" above it holds extra bytes after them. Every format starts with X, Y, Z as
/// int32 (the record values; coordinate = value × scale + offset, §2.4 "X, Y, and Z offset").
inline constexpr std::array<std::size_t, 11> record_base_size{20, 28, 26, 34, 57, 63,
                                                              30, 36, 38, 59, 67};
inline constexpr unsigned newest_point_format = 10;

/// LASzip marks compressed point data (.laz) by setting bit 7 of the point format byte (some of
/// its versions bit 6): a format byte with either is no uncompressed LAS format.
inline constexpr unsigned compression_bits = 0xC0;

/// Point Data Record Format 6 (§2.6.7), the one vcm writes: X Y Z int32 at 0, 4, 8, intensity
/// uint16 at 12, return number (bits 0-3) and number of returns (bits 4-7) at 14, classification
/// flags, scanner channel, scan direction and edge of flight line at 15, classification at 16,
/// user data at 17, scan angle int16 at 18, point source ID at 20, GPS time double at 22.
inline constexpr unsigned written_point_format = 6;
inline constexpr std::size_t returns_at = 14;
inline constexpr std::uint8_t single_return = 0x11;  //!< return 1 of 1

// ---- Variable Length Records (§2.5) and the Extra Bytes VLR (§4.3) ----------------------------
/// A VLR header: reserved uint16, user ID char[16] at 2, record ID uint16 at 18, record length
/// after header uint16 at 20, description char[32] at 22.
inline constexpr std::size_t vlr_header_size = 54;
inline constexpr std::size_t vlr_user_id_at = 2;
inline constexpr std::size_t vlr_record_id_at = 18;
inline constexpr std::size_t vlr_length_at = 20;
inline constexpr std::size_t vlr_description_at = 22;
inline constexpr std::string_view extra_bytes_user_id = "LASF_Spec";
inline constexpr std::uint16_t extra_bytes_record_id = 4;

/// One Extra Bytes descriptor (struct EXTRA_BYTES): reserved[2], data_type at 2, options at 3,
/// name char[32] at 4, unused[4], no_data, min, max, scale, offset (8 bytes each, with 16
/// deprecated bytes after each), description char[32] at 160.
inline constexpr std::size_t extra_bytes_descriptor_size = 192;
inline constexpr std::size_t extra_bytes_data_type_at = 2;
inline constexpr std::size_t extra_bytes_options_at = 3;
inline constexpr std::size_t extra_bytes_name_at = 4;
inline constexpr std::size_t extra_bytes_name_size = 32;
inline constexpr std::size_t extra_bytes_description_at = 160;
/// Table "Values for data_type Field": 6 is "long" (signed, 4 bytes), 10 is "double" (8 bytes).
inline constexpr std::uint8_t extra_bytes_int32 = 6;
inline constexpr std::uint8_t extra_bytes_double = 10;

}  // namespace vcm::detail::las
