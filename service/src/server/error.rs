//! The one JSON error envelope of the HTTP API: `{"error": {"code", "path", "reason"}}`.

use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use serde::Serialize;

use crate::request::RequestError;
use crate::wire::FieldError;

/// What kind of error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ErrorCode {
    /// 400: the body is not JSON.
    MalformedJson,
    /// 422: a value is wrong (`path` names it).
    InvalidValue,
    /// 413: the body is larger than the server's limit.
    PayloadTooLarge,
    /// 404: no such route or example.
    NotFound,
    /// 405: the route has no such method.
    MethodNotAllowed,
    /// 503: every slot of this kind is taken; retry after `Retry-After` seconds.
    Busy,
    /// 503: the server is shutting down.
    ShuttingDown,
}

impl ErrorCode {
    /// The name, as in the body and the metrics' `reason` label.
    pub fn name(self) -> &'static str {
        match self {
            ErrorCode::MalformedJson => "malformed_json",
            ErrorCode::InvalidValue => "invalid_value",
            ErrorCode::PayloadTooLarge => "payload_too_large",
            ErrorCode::NotFound => "not_found",
            ErrorCode::MethodNotAllowed => "method_not_allowed",
            ErrorCode::Busy => "busy",
            ErrorCode::ShuttingDown => "shutting_down",
        }
    }
}

/// The error's details.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct ErrorDetail {
    /// What kind of error.
    pub code: ErrorCode,
    /// The JSON path of the field at fault (`flight.rocket.components[2].span_m`), when one is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    /// Why, in words.
    pub reason: String,
}

/// The body of every error response.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct ErrorBody {
    /// The error.
    pub error: ErrorDetail,
}

/// An error response.
#[derive(Clone, Debug, PartialEq)]
pub struct ApiError {
    /// HTTP status.
    pub status: StatusCode,
    /// The body.
    pub body: ErrorBody,
    /// Seconds for `Retry-After` (503).
    pub retry_after_s: Option<u64>,
}

impl ApiError {
    /// A new error.
    pub fn new(status: StatusCode, code: ErrorCode, path: Option<String>, reason: impl Into<String>) -> Self {
        Self {
            status,
            body: ErrorBody { error: ErrorDetail { code, path, reason: reason.into() } },
            retry_after_s: None,
        }
    }

    /// 503 Busy with a Retry-After.
    pub fn busy(what: &str, retry_after_s: u64) -> Self {
        let mut e = Self::new(
            StatusCode::SERVICE_UNAVAILABLE,
            ErrorCode::Busy,
            None,
            format!("every {what} slot is taken: retry later"),
        );
        e.retry_after_s = Some(retry_after_s);
        e
    }

    /// 503 while shutting down.
    pub fn shutting_down() -> Self {
        let mut e =
            Self::new(StatusCode::SERVICE_UNAVAILABLE, ErrorCode::ShuttingDown, None, "the server is shutting down");
        e.retry_after_s = Some(1);
        e
    }

    /// 404.
    pub fn not_found(reason: impl Into<String>) -> Self {
        Self::new(StatusCode::NOT_FOUND, ErrorCode::NotFound, None, reason)
    }

    /// The code.
    pub fn code(&self) -> ErrorCode {
        self.body.error.code
    }
}

impl From<FieldError> for ApiError {
    fn from(e: FieldError) -> Self {
        Self::new(
            StatusCode::UNPROCESSABLE_ENTITY,
            ErrorCode::InvalidValue,
            (!e.path.is_empty()).then_some(e.path),
            e.reason,
        )
    }
}

impl From<RequestError> for ApiError {
    fn from(e: RequestError) -> Self {
        match e {
            RequestError::Invalid(f) => f.into(),
            m @ RequestError::Malformed { .. } => {
                Self::new(StatusCode::BAD_REQUEST, ErrorCode::MalformedJson, None, m.to_string())
            }
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let mut r = (self.status, axum::Json(self.body)).into_response();
        if let Some(s) = self.retry_after_s {
            r.headers_mut().insert(header::RETRY_AFTER, HeaderValue::from(s));
        }
        r
    }
}
