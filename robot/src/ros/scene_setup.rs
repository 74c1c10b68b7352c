//! The scene-setup port over ROS: the services `embody sim` offers beyond Baxter's interface
//! (Embody's own `embody_msgs`), their wire format, and the simulator's side of them. The ROS
//! adapter calls them ([`crate::ros::RosLink`]'s [`SceneSetup`]).

use nalgebra::{Point3, Vector3};
use roslibrust::ServiceError;
use roslibrust::ros1::ServiceServer;

use super::msg::{embody_msgs, geometry_msgs};
use super::names;
use super::session::RosNode;
use crate::{Arrangement, ObjectSupport, PlacedObject, SceneSetup, Side, SimLink};

type Codes = embody_msgs::GetArrangementResponse;

fn support_code(support: ObjectSupport) -> u8 {
    match support {
        ObjectSupport::Table => Codes::TABLE,
        ObjectSupport::Container => Codes::CONTAINER,
        ObjectSupport::Floor => Codes::FLOOR,
        ObjectSupport::OnObject => Codes::ON_OBJECT,
        ObjectSupport::Held(Side::Left) => Codes::HELD_LEFT,
        ObjectSupport::Held(Side::Right) => Codes::HELD_RIGHT,
        ObjectSupport::Falling => Codes::FALLING,
    }
}

fn support_from_code(code: u8) -> Option<ObjectSupport> {
    Some(match code {
        Codes::TABLE => ObjectSupport::Table,
        Codes::CONTAINER => ObjectSupport::Container,
        Codes::FLOOR => ObjectSupport::Floor,
        Codes::ON_OBJECT => ObjectSupport::OnObject,
        Codes::HELD_LEFT => ObjectSupport::Held(Side::Left),
        Codes::HELD_RIGHT => ObjectSupport::Held(Side::Right),
        Codes::FALLING => ObjectSupport::Falling,
        _ => return None,
    })
}

pub(crate) fn point_msg(p: &Point3<f64>) -> geometry_msgs::Point {
    geometry_msgs::Point {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

pub(crate) fn point_from_msg(p: &geometry_msgs::Point) -> Point3<f64> {
    Point3::new(p.x, p.y, p.z)
}

fn arrangement_msg(arrangement: &Arrangement) -> embody_msgs::GetArrangementResponse {
    let size = arrangement.box_outer_size;
    embody_msgs::GetArrangementResponse {
        box_bottom_center: point_msg(&arrangement.box_bottom_in_base),
        box_outer_size: geometry_msgs::Vector3 {
            x: size.x,
            y: size.y,
            z: size.z,
        },
        names: arrangement.objects.iter().map(|o| o.name.clone()).collect(),
        positions: arrangement
            .objects
            .iter()
            .map(|o| point_msg(&o.position_in_base))
            .collect(),
        supports: arrangement
            .objects
            .iter()
            .map(|o| support_code(o.support))
            .collect(),
    }
}

/// The arrangement an answer tells; `None` when its lists differ in length or a support code is
/// unknown.
pub(crate) fn arrangement_from_msg(
    msg: &embody_msgs::GetArrangementResponse,
) -> Option<Arrangement> {
    let count = msg.names.len();
    if msg.positions.len() != count || msg.supports.len() != count {
        return None;
    }
    let objects = msg
        .names
        .iter()
        .zip(&msg.positions)
        .zip(&msg.supports)
        .map(|((name, position), code)| {
            Some(PlacedObject {
                name: name.clone(),
                position_in_base: point_from_msg(position),
                support: support_from_code(*code)?,
            })
        })
        .collect::<Option<Vec<_>>>()?;
    let size = &msg.box_outer_size;
    Some(Arrangement {
        box_bottom_in_base: point_from_msg(&msg.box_bottom_center),
        box_outer_size: Vector3::new(size.x, size.y, size.z),
        objects,
    })
}

/// Advertises the three scene-setup services for the simulator behind `link`.
pub(crate) async fn advertise(
    node: &RosNode,
    link: &SimLink,
) -> Result<[ServiceServer; 3], String> {
    let object_link = link.clone();
    let place_object = node
        .advertise_service::<embody_msgs::PlaceObject, _>(
            names::PLACE_OBJECT_SERVICE,
            move |request: embody_msgs::PlaceObjectRequest| {
                let placed = object_link.place_object(&request.name, [request.x, request.y]);
                Ok(match placed {
                    Ok(position) => embody_msgs::PlaceObjectResponse {
                        found: true,
                        position: point_msg(&position),
                    },
                    Err(_) => embody_msgs::PlaceObjectResponse::default(),
                })
            },
        )
        .await?;
    let box_link = link.clone();
    let place_box = node
        .advertise_service::<embody_msgs::PlaceBox, _>(
            names::PLACE_BOX_SERVICE,
            move |request: embody_msgs::PlaceBoxRequest| {
                let bottom = box_link
                    .place_box([request.x, request.y])
                    .map_err(|e| ServiceError::msg(e.to_string()))?;
                Ok(embody_msgs::PlaceBoxResponse {
                    bottom_center: point_msg(&bottom),
                })
            },
        )
        .await?;
    let arrangement_link = link.clone();
    let arrangement = node
        .advertise_service::<embody_msgs::GetArrangement, _>(
            names::ARRANGEMENT_SERVICE,
            move |_: embody_msgs::GetArrangementRequest| {
                let arrangement = arrangement_link
                    .arrangement()
                    .map_err(|e| ServiceError::msg(e.to_string()))?;
                Ok(arrangement_msg(&arrangement))
            },
        )
        .await?;
    Ok([place_object, place_box, arrangement])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{SceneConfig, SimBaxter, SimConfig};

    #[test]
    fn an_arrangement_survives_the_wire() {
        let baxter = crate::Baxter::embedded().unwrap();
        let link = SimLink::new(SimBaxter::new(
            baxter,
            SimConfig {
                scene: SceneConfig::default(),
                ..SimConfig::default()
            },
        ));
        let mut arrangement = link.arrangement().unwrap();
        arrangement.objects[0].support = ObjectSupport::Held(Side::Right);
        let msg = arrangement_msg(&arrangement);
        assert_eq!(arrangement_from_msg(&msg), Some(arrangement));
        let mut bad = msg;
        bad.supports[0] = 99;
        assert_eq!(arrangement_from_msg(&bad), None);
    }
}
