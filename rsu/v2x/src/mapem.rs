//! MAPEM (ETSI TS 103 301; its MapData is ISO TS 19091's, SAE J2735's)
//! from the course: one message per intersection, sent in turn.
//!
//! The reference point is the middle of the intersection (the mean of its
//! approaches' stop and zone-end points). Each approach `k` (0-based, in
//! the course's order) is two lanes:
//!
//! - ingress lane `2k + 1`: nodes from its stop line (the first node) back
//!   along its waypoints, up to [`LANE_M`] or [`MAX_NODES`] nodes; its
//!   `connectsTo` names the egress lane and the approach's signal group;
//! - egress lane `2k + 2`: from the zone's end forward the same way.
//!
//! Offsets are in centimetres: the first node's from the reference point,
//! each next node's from the one before (J2735's rule), each in the
//! smallest of the standard's `Node-XY` sizes that holds it (±5.11 m up to
//! ±327.67 m).

use c_its_parser::standards::cdd_2_2_1::etsi_its_cdd as cdd;
use c_its_parser::standards::dsrc_2_2_1::etsi_its_dsrc as dsrc;
use c_its_parser::standards::mapem_2_2_1::mapem_pdu_descriptions::MAPEM;
use rasn::types::{BitString, FixedBitString};
use waypoints::{Enu, LatLon, LocalFrame, Route};

use crate::spatem::{descriptive, header, Layout};
use crate::V2xError;

/// `ItsPduHeader.messageId` of a MAPEM.
pub const MESSAGE_ID: u8 = 5;
/// How far a lane's nodes reach from the stop line (or the zone's end), m.
pub const LANE_M: f64 = 100.0;
/// At most this many nodes per lane (the standard allows 63).
pub const MAX_NODES: usize = 34;
/// `LaneDirection` bits and `AllowedManeuvers`' straight-ahead bit.
const INGRESS: usize = 0;
const EGRESS: usize = 1;
const STRAIGHT: usize = 0;

/// Centimetres, as the standard's offsets count.
fn cm(m: f64) -> i32 {
    (m * 100.0).round() as i32
}

/// One offset in the smallest `Node-XY` that holds it.
fn offset(dx: i32, dy: i32, lane: &str) -> Result<dsrc::NodeOffsetPointXY, V2xError> {
    use dsrc::NodeOffsetPointXY as N;
    let m = dx.abs().max(dy.abs());
    let (x, y) = (dx as i16, dy as i16);
    Ok(match m {
        0..=511 => N::node_XY1(dsrc::NodeXY20b::new(dsrc::OffsetB10(x), dsrc::OffsetB10(y))),
        512..=1023 => N::node_XY2(dsrc::NodeXY22b::new(dsrc::OffsetB11(x), dsrc::OffsetB11(y))),
        1024..=2047 => N::node_XY3(dsrc::NodeXY24b::new(dsrc::OffsetB12(x), dsrc::OffsetB12(y))),
        2048..=4095 => N::node_XY4(dsrc::NodeXY26b::new(dsrc::OffsetB13(x), dsrc::OffsetB13(y))),
        4096..=8191 => N::node_XY5(dsrc::NodeXY28b::new(dsrc::OffsetB14(x), dsrc::OffsetB14(y))),
        8192..=32767 => N::node_XY6(dsrc::NodeXY32b::new(dsrc::OffsetB16(x), dsrc::OffsetB16(y))),
        _ => {
            return Err(V2xError::Content(format!(
                "lane {lane:?}: a node {:.1} m from the one before (the standard's offsets reach 327.67 m)",
                f64::from(m) / 100.0
            )))
        }
    })
}

/// The (east, north) centimetres an offset holds.
#[must_use]
pub fn offset_cm(o: &dsrc::NodeOffsetPointXY) -> Option<(i32, i32)> {
    use dsrc::NodeOffsetPointXY as N;
    Some(match o {
        N::node_XY1(n) => (n.x.0.into(), n.y.0.into()),
        N::node_XY2(n) => (n.x.0.into(), n.y.0.into()),
        N::node_XY3(n) => (n.x.0.into(), n.y.0.into()),
        N::node_XY4(n) => (n.x.0.into(), n.y.0.into()),
        N::node_XY5(n) => (n.x.0.into(), n.y.0.into()),
        N::node_XY6(n) => (n.x.0.into(), n.y.0.into()),
        N::node_LatLon(_) | N::regional(_) => return None,
    })
}

/// Points along `lane` from `from_m`, backwards (ingress) or forwards: the
/// point at `from_m` itself, then the waypoints up to [`LANE_M`] away.
fn nodes_along(line: &waypoints::Polyline, from_m: f64, backwards: bool) -> Vec<Enu> {
    let len = line.length_m();
    let mut out = vec![line.pose_at(from_m).0];
    let mut ahead: Vec<(f64, Enu)> = (0..line.points().len())
        .filter_map(|i| {
            let s = line.s_of_point(i);
            let mut d = if backwards { from_m - s } else { s - from_m };
            if line.closed() {
                d = d.rem_euclid(len);
            }
            (d > 0.5 && d <= LANE_M).then_some((d, line.points()[i]))
        })
        .collect();
    ahead.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.extend(ahead.into_iter().map(|(_, p)| p).take(MAX_NODES - 1));
    out
}

fn node_list(
    points: &[LatLon],
    reference: &LocalFrame,
    lane: &str,
) -> Result<dsrc::NodeListXY, V2xError> {
    if points.len() < 2 {
        return Err(V2xError::Content(format!(
            "lane {lane:?}: fewer than 2 points within {LANE_M} m of the intersection"
        )));
    }
    let mut nodes = Vec::with_capacity(points.len());
    let mut last = (0, 0);
    for p in points {
        let q = reference.to_local(*p);
        let here = (cm(q.east_m), cm(q.north_m));
        nodes.push(dsrc::NodeXY::new(
            offset(here.0 - last.0, here.1 - last.1, lane)?,
            None,
        ));
        last = here;
    }
    Ok(dsrc::NodeListXY::nodes(dsrc::NodeSetXY(nodes)))
}

fn bits<const N: usize>(set: &[usize]) -> FixedBitString<N> {
    let mut b = FixedBitString::<N>::ZERO;
    for &i in set {
        b.set(i, true);
    }
    b
}

/// A lane of the map.
struct LaneSpec<'a> {
    id: u8,
    name: String,
    approach: u8,
    ingress: bool,
    points: Vec<LatLon>,
    /// The egress lane it leads to and the signal group that lets it.
    connects: Option<(u8, u8)>,
    lane: &'a str,
}

fn generic_lane(l: &LaneSpec<'_>, reference: &LocalFrame) -> Result<dsrc::GenericLane, V2xError> {
    let connects_to = l.connects.map(|(to, group)| {
        dsrc::ConnectsToList(vec![dsrc::Connection::new(
            dsrc::ConnectingLane::new(
                dsrc::LaneID(to),
                Some(dsrc::AllowedManeuvers(bits::<12>(&[STRAIGHT]))),
            ),
            None,
            Some(dsrc::SignalGroupID(group)),
            None,
            None,
        )])
    });
    let attributes = dsrc::LaneAttributes::new(
        dsrc::LaneDirection(bits::<2>(&[if l.ingress { INGRESS } else { EGRESS }])),
        dsrc::LaneSharing(FixedBitString::<10>::ZERO),
        dsrc::LaneTypeAttributes::vehicle(dsrc::LaneAttributesVehicle(BitString::repeat(false, 8))),
        None,
    );
    Ok(dsrc::GenericLane::new(
        dsrc::LaneID(l.id),
        descriptive(&l.name),
        l.ingress.then_some(dsrc::ApproachID(l.approach)),
        (!l.ingress).then_some(dsrc::ApproachID(l.approach)),
        attributes,
        l.ingress
            .then(|| dsrc::AllowedManeuvers(bits::<12>(&[STRAIGHT]))),
        node_list(&l.points, reference, l.lane)?,
        connects_to,
        None,
        None,
    ))
}

/// The middle of intersection `i`: the mean of its approaches' stop and
/// zone-end points.
fn reference_point(x: &waypoints::Intersection) -> LatLon {
    let pts: Vec<LatLon> = x
        .approaches
        .iter()
        .flat_map(|a| [a.stop_deg, a.end_deg])
        .collect();
    let n = pts.len().max(1) as f64;
    LatLon {
        lat_deg: pts.iter().map(|p| p.lat_deg).sum::<f64>() / n,
        lon_deg: pts.iter().map(|p| p.lon_deg).sum::<f64>() / n,
    }
}

/// Approach `k` of intersection `i` as its ingress and egress lanes.
fn approach_lanes(
    (i, x): (usize, &waypoints::Intersection),
    (k, a): (usize, &waypoints::Approach),
    route: &Route,
    layout: &Layout,
    frame: &LocalFrame,
) -> Result<[dsrc::GenericLane; 2], V2xError> {
    let lane = route.lane(&a.lane).ok_or_else(|| {
        V2xError::Content(format!("intersection {:?}: no lane {:?}", x.id, a.lane))
    })?;
    let stop = lane
        .stops()
        .iter()
        .find(|s| s.intersection == i)
        .ok_or_else(|| V2xError::Content(format!("lane {:?}: no stop at {:?}", a.lane, x.id)))?;
    let to_geo = |p: Vec<Enu>| p.into_iter().map(|q| route.frame().to_geo(q)).collect();
    let group = layout.group_number(&a.signal_group).ok_or_else(|| {
        V2xError::Content(format!(
            "signal group {:?} is not the light's",
            a.signal_group
        ))
    })?;
    let (k8, name) = (u8::try_from(k).unwrap_or(u8::MAX / 2), &a.lane);
    Ok([
        generic_lane(
            &LaneSpec {
                id: 2 * k8 + 1,
                name: format!("{name} in"),
                approach: k8 + 1,
                ingress: true,
                points: to_geo(nodes_along(&lane.line, stop.stop_m, true)),
                connects: Some((2 * k8 + 2, group)),
                lane: name,
            },
            frame,
        )?,
        generic_lane(
            &LaneSpec {
                id: 2 * k8 + 2,
                name: format!("{name} out"),
                approach: k8 + 1,
                ingress: false,
                points: to_geo(nodes_along(&lane.line, stop.stop_m + stop.zone_m, false)),
                connects: None,
                lane: name,
            },
            frame,
        )?,
    ])
}

/// The MAPEMs of `course` (one per intersection), sent by the station
/// `layout` names; `revision` is the map's (it changes when the course
/// does).
pub fn from_course(
    course: &waypoints::Course,
    route: &Route,
    layout: &Layout,
    revision: u8,
) -> Result<Vec<MAPEM>, V2xError> {
    let mut out = Vec::new();
    for (i, x) in course.intersections.iter().enumerate() {
        let reference = reference_point(x);
        let frame = LocalFrame::new(reference);
        let mut lanes = Vec::new();
        for (k, a) in x.approaches.iter().enumerate() {
            lanes.extend(approach_lanes((i, x), (k, a), route, layout, &frame)?);
        }
        let id = u16::try_from(i + 1).unwrap_or(u16::MAX);
        let geometry = dsrc::IntersectionGeometry::new(
            descriptive(&x.id),
            dsrc::IntersectionReferenceID::new(None, dsrc::IntersectionID(id)),
            dsrc::MsgCount(revision % 128),
            dsrc::Position3D::new(
                cdd::Latitude((reference.lat_deg * 1e7).round() as i32),
                cdd::Longitude((reference.lon_deg * 1e7).round() as i32),
                None,
                None,
            ),
            None,
            None,
            dsrc::LaneList(lanes),
            None,
            None,
        );
        out.push(MAPEM {
            header: header(MESSAGE_ID, layout.station_id),
            map: dsrc::MapData::new(
                None,
                dsrc::MsgCount(revision % 128),
                Some(dsrc::LayerType::intersectionData),
                None,
                Some(dsrc::IntersectionGeometryList(vec![geometry])),
                None,
                None,
                None,
                None,
            ),
        });
    }
    Ok(out)
}

/// A lane as a car (or a student) reads it back.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneReading {
    pub id: u8,
    pub name: String,
    pub ingress: bool,
    /// Its nodes, the first at the stop line (ingress) or the zone's end.
    pub points: Vec<LatLon>,
    /// (lane it leads to, signal group).
    pub connections: Vec<(u8, Option<u8>)>,
}

/// One intersection of a MAPEM, read back.
#[derive(Debug, Clone, PartialEq)]
pub struct MapReading {
    pub id: u16,
    pub name: String,
    pub revision: u8,
    pub reference: LatLon,
    pub lanes: Vec<LaneReading>,
}

/// Read a MAPEM's intersections. Refused: a wrong version or message id,
/// no intersections, a lane whose nodes are not `Node-XY` offsets.
pub fn read(msg: &MAPEM) -> Result<Vec<MapReading>, V2xError> {
    crate::check_header(&msg.header, MESSAGE_ID)?;
    let list = msg
        .map
        .intersections
        .as_ref()
        .ok_or_else(|| V2xError::Content("a map with no intersections".into()))?;
    list.0.iter().map(read_intersection).collect()
}

fn read_intersection(g: &dsrc::IntersectionGeometry) -> Result<MapReading, V2xError> {
    let reference = LatLon {
        lat_deg: f64::from(g.ref_point.lat.0) / 1e7,
        lon_deg: f64::from(g.ref_point.long.0) / 1e7,
    };
    let frame = LocalFrame::new(reference);
    let mut lanes = Vec::new();
    for l in &g.lane_set.0 {
        let dsrc::NodeListXY::nodes(set) = &l.node_list else {
            return Err(V2xError::Unsupported(format!(
                "lane {}: a computed lane",
                l.lane_id.0
            )));
        };
        let mut at = (0i64, 0i64);
        let mut points = Vec::with_capacity(set.0.len());
        for n in &set.0 {
            let (dx, dy) = offset_cm(&n.delta).ok_or_else(|| {
                V2xError::Unsupported(format!(
                    "lane {}: a node that is not an X/Y offset",
                    l.lane_id.0
                ))
            })?;
            at = (at.0 + i64::from(dx), at.1 + i64::from(dy));
            points.push(frame.to_geo(Enu::new(at.0 as f64 / 100.0, at.1 as f64 / 100.0)));
        }
        lanes.push(LaneReading {
            id: l.lane_id.0,
            name: l
                .name
                .as_ref()
                .map_or_else(String::new, |n| n.0.to_string()),
            ingress: l.lane_attributes.directional_use.0[INGRESS],
            points,
            connections: l.connects_to.as_ref().map_or_else(Vec::new, |c| {
                c.0.iter()
                    .map(|c| {
                        (
                            c.connecting_lane.lane.0,
                            c.signal_group.as_ref().map(|s| s.0),
                        )
                    })
                    .collect()
            }),
        });
    }
    Ok(MapReading {
        id: g.id.id.0,
        name: g
            .name
            .as_ref()
            .map_or_else(String::new, |n| n.0.to_string()),
        revision: g.revision.0,
        reference,
        lanes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lots_map_has_each_approach_from_its_stop_line_within_a_centimetre() {
        let course = waypoints::builtin::campus_lot();
        let route = Route::new(&course).unwrap();
        let layout = Layout::of(&course, 1);
        let maps = from_course(&course, &route, &layout, 3).unwrap();
        assert_eq!(maps.len(), course.intersections.len());
        let read_back = read(&maps[0]).unwrap();
        let x = &read_back[0];
        assert_eq!((x.id, x.revision), (1, 3));
        let approaches = &course.intersections[0].approaches;
        assert_eq!(x.lanes.len(), 2 * approaches.len());
        for (k, a) in approaches.iter().enumerate() {
            let ingress = &x.lanes[2 * k];
            assert!(ingress.ingress);
            assert_eq!(ingress.name, format!("{} in", a.lane));
            // The stop line is where the lane passes the approach's stop
            // point (a car stops on its lane).
            let lane_route = route.lane(&a.lane).unwrap();
            let stop = &lane_route.stops()[0];
            let on_lane = |s_m: f64| route.frame().to_geo(lane_route.line.pose_at(s_m).0);
            let off = waypoints::haversine_m(ingress.points[0], on_lane(stop.stop_m));
            assert!(off < 0.02, "stop line {off} m off");
            assert!(waypoints::haversine_m(ingress.points[0], a.stop_deg) < 0.1);
            let egress = &x.lanes[2 * k + 1];
            assert!(!egress.ingress);
            let end = on_lane(stop.stop_m + stop.zone_m);
            assert!(waypoints::haversine_m(egress.points[0], end) < 0.02);
            let group = layout.group_number(&a.signal_group);
            assert_eq!(ingress.connections, vec![(egress.id, group)]);
            assert!(ingress.points.len() >= 10, "{} nodes", ingress.points.len());
            // Every node after the stop line is one of the lane's waypoints.
            let lane = course.lane(&a.lane).unwrap();
            for p in &ingress.points[1..] {
                let nearest = lane
                    .points_deg
                    .iter()
                    .map(|w| waypoints::haversine_m(*w, *p))
                    .fold(f64::INFINITY, f64::min);
                assert!(nearest < 0.02, "{nearest} m from a waypoint");
            }
        }
    }

    #[test]
    fn offsets_take_the_smallest_size_and_refuse_beyond_the_largest() {
        assert!(matches!(
            offset(511, -3, "l"),
            Ok(dsrc::NodeOffsetPointXY::node_XY1(_))
        ));
        assert!(matches!(
            offset(0, -512, "l"),
            Ok(dsrc::NodeOffsetPointXY::node_XY2(_))
        ));
        assert!(matches!(
            offset(32_767, 0, "l"),
            Ok(dsrc::NodeOffsetPointXY::node_XY6(_))
        ));
        let e = offset(40_000, 0, "north").unwrap_err().to_string();
        assert!(e.contains("lane \"north\"") && e.contains("400.0 m"), "{e}");
        for (x, y) in [(5, -7), (-1000, 900), (30_000, -20_000)] {
            assert_eq!(offset_cm(&offset(x, y, "l").unwrap()), Some((x, y)));
        }
    }
}
