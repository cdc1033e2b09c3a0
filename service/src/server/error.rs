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
    /// 415: the body is not declared as JSON.
    UnsupportedMediaType,
    /// 408: the request's body did not arrive within `HPR_BODY_TIMEOUT_S`.
    RequestTimeout,
    /// 422: the request would cost more than the server's budget (`path` names what to lower).
    OverBudget,
    /// 401: an API key is required and none, or an unknown one, was given.
    Unauthorized,
    /// 429: this key's request rate is over its limit; retry after `Retry-After` seconds.
    RateLimited,
    /// 429: this key's quota for the period is used up, or it has as many streams open as it
    /// may; retry after `Retry-After` seconds.
    QuotaExceeded,
    /// 500: a bug in the server (a contained panic); the request id is in the logs.
    Internal,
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
            ErrorCode::UnsupportedMediaType => "unsupported_media_type",
            ErrorCode::RequestTimeout => "request_timeout",
            ErrorCode::OverBudget => "over_budget",
            ErrorCode::Unauthorized => "unauthorized",
            ErrorCode::RateLimited => "rate_limited",
            ErrorCode::QuotaExceeded => "quota_exceeded",
            ErrorCode::Internal => "internal",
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

/// The most characters of a reason an error carries: the reasons are short, and what a client
/// sent (a field name, an example's name) comes back cut to this.
pub const MAX_REASON_CHARS: usize = 500;
/// The most characters of a path an error carries.
pub const MAX_PATH_CHARS: usize = 200;

impl ApiError {
    /// A new error; its reason and path are cut to `MAX_REASON_CHARS` and `MAX_PATH_CHARS`.
    pub fn new(status: StatusCode, code: ErrorCode, path: Option<String>, reason: impl Into<String>) -> Self {
        let reason = crate::request::clip(&reason.into(), MAX_REASON_CHARS);
        let path = path.map(|p| crate::request::clip(&p, MAX_PATH_CHARS));
        Self { status, body: ErrorBody { error: ErrorDetail { code, path, reason } }, retry_after_s: None }
    }

    /// 500, for a contained panic.
    pub fn internal() -> Self {
        Self::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            ErrorCode::Internal,
            None,
            "the server failed on this request (a bug, logged with the request id)",
        )
    }

    /// 429 with a Retry-After.
    pub fn limited(code: ErrorCode, reason: impl Into<String>, retry_after_s: u64) -> Self {
        let mut e = Self::new(StatusCode::TOO_MANY_REQUESTS, code, None, reason);
        e.retry_after_s = Some(retry_after_s.max(1));
        e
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
